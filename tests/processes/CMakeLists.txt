# dfsim's process mode end to end: every robot a dfagent, its drives emulated on its own vcan
# bus. Each test program runs under scripts/run-with-vcan.sh (natively or in user-mode Linux)
# with one interface per agent, and runs dfsim as a child. Label `processes`.
if(TARGET dfcov_sim_processes AND TARGET dfagent)
  find_package(nlohmann_json REQUIRED)
  # dfcov_add_processes_test(NAME name SOURCES ... INTERFACES n)
  function(dfcov_add_processes_test)
    cmake_parse_arguments(T "" "NAME;INTERFACES" "SOURCES" ${ARGN})
    dfcov_add_test(NAME ${T_NAME} SOURCES ${T_SOURCES} LIBS dfcov_common nlohmann_json::nlohmann_json LABELS processes
                   RUNNER ${PROJECT_SOURCE_DIR}/scripts/run-with-vcan.sh)
    set_property(TEST ${T_NAME} APPEND PROPERTY ENVIRONMENT "DFCOV_VCAN_COUNT=${T_INTERFACES}"
                                                           "${DFCOV_CYCLONEDDS_ENV}")
    set_tests_properties(${T_NAME} PROPERTIES TIMEOUT 600)
    target_compile_definitions(${T_NAME} PRIVATE
      DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
      DFCOV_PROCESS_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
      DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
    add_dependencies(${T_NAME} dfsim dfagent)
  endfunction()

  dfcov_add_processes_test(NAME test_processes_deployment SOURCES test_processes_deployment.cpp INTERFACES 4)
  dfcov_add_processes_test(NAME test_processes_agent_stops SOURCES test_processes_agent_stops.cpp INTERFACES 3)
  dfcov_add_processes_test(NAME test_processes_effective SOURCES test_processes_effective.cpp INTERFACES 3)
  dfcov_add_processes_test(NAME test_processes_retask SOURCES test_processes_retask.cpp INTERFACES 4)
  dfcov_add_processes_test(NAME test_processes_realtime SOURCES test_processes_realtime.cpp INTERFACES 2)
  dfcov_add_processes_test(NAME test_processes_connectivity SOURCES test_processes_connectivity.cpp INTERFACES 4)
  target_link_libraries(test_processes_connectivity PRIVATE dfcov_controller)  # link_weight, for the truth
  dfcov_add_processes_test(NAME test_processes_obstacles SOURCES test_processes_obstacles.cpp INTERFACES 3)
  dfcov_add_processes_test(NAME test_processes_drift SOURCES test_processes_drift.cpp INTERFACES 3)
  # Ideal actuation needs no CAN: the same support, run natively (not under run-with-vcan.sh).
  dfcov_add_test(NAME test_processes_ideal SOURCES test_processes_ideal.cpp
                 LIBS dfcov_common nlohmann_json::nlohmann_json LABELS processes)
  set_property(TEST test_processes_ideal APPEND PROPERTY ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV}")
  set_tests_properties(test_processes_ideal PROPERTIES TIMEOUT 900)
  target_compile_definitions(test_processes_ideal PRIVATE
    DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
    DFCOV_PROCESS_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
    DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  add_dependencies(test_processes_ideal dfsim dfagent)
  # Refusals checked before anything starts (no DDS traffic, no CAN).
  dfcov_add_test(NAME test_process_mode_refusal SOURCES test_process_mode_refusal.cpp LIBS dfcov_sim_processes
                 LABELS scenario)
  # The agent file dfsim writes is the one dfagent reads (no processes, no CAN).
  dfcov_add_test(NAME test_process_agent_file SOURCES test_process_agent_file.cpp
                 LIBS dfcov_sim_processes dfcov_agent_file LABELS scenario)
  # The plant's wheel torques → body wrench (no processes, no CAN).
  dfcov_add_test(NAME test_process_wheel_wrench SOURCES test_process_wheel_wrench.cpp LIBS dfcov_sim_processes
                 LABELS scenario)
endif()

# The [[retask]] table of the scenario loader (no processes, no CAN).
dfcov_add_test(NAME test_retask_scenario SOURCES test_retask_scenario.cpp LIBS dfcov_sim_scenario LABELS scenario)
target_compile_definitions(test_retask_scenario PRIVATE DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
