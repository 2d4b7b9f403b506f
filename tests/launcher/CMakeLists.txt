# dflaunch (host_sim/launcher, docs/launcher.md). The id rule, the roster and the plan need
# neither DDS nor a clock (label unit); the process test runs dflaunch against a test-side
# DdsLink on a private domain (tests/dds/dds_test_support.hpp) over the loopback configuration
# (label dds).
if(TARGET dflaunch)
  dfcov_add_test(NAME test_launcher_mission_id SOURCES test_launcher_mission_id.cpp
                 LIBS dfcov_launcher_core LABELS unit launcher)

  dfcov_add_test(NAME test_launcher_console SOURCES test_launcher_console.cpp LIBS dfcov_launcher LABELS unit launcher)

  dfcov_add_test(NAME test_launcher_plan SOURCES test_launcher_plan.cpp LIBS dfcov_launcher LABELS unit launcher)
  target_compile_definitions(test_launcher_plan PRIVATE
                             DFCOV_PROCESS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/processes/scenarios")

  dfcov_add_test(NAME test_launcher_process SOURCES test_dflaunch_process.cpp
                 LIBS dfcov_dds_link dfcov_common LABELS dds launcher)
  target_include_directories(test_launcher_process PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds ${PROJECT_SOURCE_DIR}/tests/vcan)
  target_compile_definitions(test_launcher_process PRIVATE DFLAUNCH_PATH="$<TARGET_FILE:dflaunch>"
                             DFCOV_PROCESS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/processes/scenarios")
  get_test_property(test_launcher_process ENVIRONMENT _env)
  set_tests_properties(test_launcher_process PROPERTIES ENVIRONMENT "${_env};${DFCOV_CYCLONEDDS_ENV}" TIMEOUT 180)
  add_dependencies(test_launcher_process dflaunch)

  add_test(NAME dflaunch_version COMMAND dflaunch --version)
  set_tests_properties(dflaunch_version PROPERTIES
    PASS_REGULAR_EXPRESSION "^dflaunch ${PROJECT_VERSION} \\(commit ([0-9a-f]+(-dirty)?|unknown)\\)"
    LABELS "unit;launcher")
endif()

# Robots without the simulator: real dfagents on the wall time base and dflaunch (label dds).
if(TARGET dflaunch AND TARGET dfagent)
  dfcov_add_test(NAME test_fleet_without_simulator SOURCES test_fleet_without_simulator.cpp
                 LIBS dfcov_dds_link dfcov_common LABELS dds launcher)
  target_include_directories(test_fleet_without_simulator PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds
                             ${PROJECT_SOURCE_DIR}/tests/vcan)
  target_compile_definitions(test_fleet_without_simulator PRIVATE DFLAUNCH_PATH="$<TARGET_FILE:dflaunch>"
                             DFAGENT_PATH="$<TARGET_FILE:dfagent>"
                             DFCOV_PROCESS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/processes/scenarios")
  get_test_property(test_fleet_without_simulator ENVIRONMENT _env)
  set_tests_properties(test_fleet_without_simulator PROPERTIES ENVIRONMENT "${_env};${DFCOV_CYCLONEDDS_ENV}" TIMEOUT 180)
  add_dependencies(test_fleet_without_simulator dflaunch dfagent)

  # The operator's e-stops typed on dflaunch's standard input, against two real dfagents.
  dfcov_add_test(NAME test_launcher_estop SOURCES test_dflaunch_estop.cpp
                 LIBS dfcov_dds_link dfcov_common dfcov_agent_core LABELS dds launcher)  # core: fault_bits.hpp
  target_include_directories(test_launcher_estop PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds ${PROJECT_SOURCE_DIR}/tests/vcan)
  target_compile_definitions(test_launcher_estop PRIVATE DFLAUNCH_PATH="$<TARGET_FILE:dflaunch>"
                             DFAGENT_PATH="$<TARGET_FILE:dfagent>"
                             DFCOV_PROCESS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/processes/scenarios")
  get_test_property(test_launcher_estop ENVIRONMENT _env)
  set_tests_properties(test_launcher_estop PROPERTIES ENVIRONMENT "${_env};${DFCOV_CYCLONEDDS_ENV}" TIMEOUT 180)
  add_dependencies(test_launcher_estop dflaunch dfagent)
endif()
