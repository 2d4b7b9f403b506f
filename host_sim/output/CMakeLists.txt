# PNG pictures of a run (line plots, maps), drawn with cairo's toy text API.
add_library(dfcov_sim_plot STATIC
  colour_map.cpp
  palette.cpp
  plot_ticks.cpp
  plot_canvas.cpp
  plot_axes.cpp
  plot_legend.cpp
  line_plot_layout.cpp
  line_plot.cpp
  map_layout.cpp
  heatmap.cpp
  colour_bar.cpp
  map_areas.cpp
  map_overlays.cpp
  map_picture.cpp
  npy_file.cpp
)
target_include_directories(dfcov_sim_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dfcov_sim_plot PUBLIC dfcov_common PkgConfig::CAIRO)
dfcov_warnings(dfcov_sim_plot)
