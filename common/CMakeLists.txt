add_library(dfcov_common STATIC
  src/grid.cpp
  src/status.cpp
  src/odrive_can_simple.cpp
)
target_include_directories(dfcov_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dfcov_common PUBLIC Eigen3::Eigen)
dfcov_restricted(dfcov_common)

# Helpers for the edge programs' text (header-only, ordinary C++; never linked into the
# controller).
add_library(dfcov_edge_text INTERFACE)
target_include_directories(dfcov_edge_text INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/edge/include)
