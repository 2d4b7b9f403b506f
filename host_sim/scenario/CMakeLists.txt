# The scenario file loader of the host simulator (docs/scenario-format.md).
add_library(dfcov_sim_scenario STATIC
  adf_table.cpp
  agent_check.cpp
  agent_fields.cpp
  agents_section.cpp
  collision_section.cpp
  comms_section.cpp
  connectivity_section.cpp
  cost_section.cpp
  diagnostics.cpp
  drift_fields.cpp
  faults_section.cpp
  field_blame.cpp
  file_text.cpp
  key_suggestion.cpp
  load_scenario.cpp
  number_text.cpp
  obstacle_checks.cpp
  obstacle_motion_table.cpp
  obstacle_radii.cpp
  obstacle_shape_table.cpp
  obstacles_section.cpp
  output_section.cpp
  plant_table.cpp
  override_apply.cpp
  point_list.cpp
  raster_csv.cpp
  raster_value_check.cpp
  retask_section.cpp
  scenario_error.cpp
  scenario_override.cpp
  second_order_keys.cpp
  sensor_table.cpp
  table_view.cpp
  task_section.cpp
  time_section.cpp
  toml_fields.cpp
  world_section.cpp
)
# Users write #include "scenario/scenario.hpp".
target_include_directories(dfcov_sim_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# toml++ stays an implementation detail: no public header includes it. Its headers are
# imported (hence SYSTEM) includes, so the strict warnings do not apply to them. The plant
# library is public: an AgentSpec holds the true plant's parameters, checked by its ranges.
target_link_libraries(dfcov_sim_scenario
  PUBLIC dfcov_controller dfcov_sim_obstacles dfcov_sim_plant
  PRIVATE tomlplusplus::tomlplusplus dfcov_edge_text)
dfcov_warnings(dfcov_sim_scenario)
