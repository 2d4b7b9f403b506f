# The DF controller library: pure computation, restricted C++ (see cmake/dfcov_flags.cmake).
add_library(dfcov_controller STATIC
  src/adf/adf.cpp
  src/adf/adf_distance_bound.cpp
  src/adf/adf_raster.cpp
  src/adf/field_of_view.cpp
  src/adf/gaussian.cpp
  src/adf/polynomial.cpp
  src/task/cost.cpp
  src/task/task_field.cpp
  src/task/task_spec.cpp
  src/decide/collision_term.cpp
  src/decide/coverage_term.cpp
  src/decide/partial_ctdf.cpp
  src/decide/input_mapping.cpp
  src/decide/step_guard.cpp
  src/decide/switching_policy.cpp
  src/decide/waypoint_term.cpp
  src/decide/waypoint_search.cpp
  src/decide/motion_model.cpp
  src/decide/descent_check.cpp
  src/decide/work_area.cpp
  src/decide/obstacle_term.cpp
  src/decide/second_order.cpp
  src/decide/braking_guard.cpp
  src/decide/resource_weights.cpp
  src/sense/proximity_scan.cpp
  src/sense/obstacle_memory.cpp
  src/estimate/coverage_estimate.cpp
  src/connect/connectivity_params.cpp
  src/connect/connectivity_term.cpp
  src/connect/lambda2_estimator.cpp
  src/connect/link_weight.cpp
  src/agent_controller.cpp
)
target_include_directories(dfcov_controller PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dfcov_controller PUBLIC dfcov_common)
dfcov_restricted(dfcov_controller)
# The window loops are sums over cells: the compiler may vectorise them only if it may reorder
# the additions. Allowed in the files that hold those loops and nowhere else (their results are
# checked against straightforward evaluation within stated tolerances); no flag here changes
# NaN or infinity handling, which the input checks rely on.
set_source_files_properties(src/decide/coverage_term.cpp src/decide/descent_check.cpp
  PROPERTIES COMPILE_OPTIONS "-fassociative-math;-fno-signed-zeros;-fno-trapping-math")
