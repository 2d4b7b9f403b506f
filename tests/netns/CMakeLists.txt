# Robots on separate hosts: network namespaces joined by veth links (scripts/netns-team.sh). Ideal
# actuation, so it runs natively (no CAN). Root is needed for the namespaces; without it the
# program says so and exits 77 (skipped).
if(TARGET dfcov_sim_processes AND TARGET dfagent)
  find_package(nlohmann_json REQUIRED)
  dfcov_add_test(NAME test_processes_netns SOURCES test_processes_netns.cpp
                 LIBS dfcov_common nlohmann_json::nlohmann_json LABELS processes netns)
  target_include_directories(test_processes_netns PRIVATE ${PROJECT_SOURCE_DIR}/tests/processes)
  set_tests_properties(test_processes_netns PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  target_compile_definitions(test_processes_netns PRIVATE
    DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
    DFCOV_PROCESS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/processes/scenarios"
    DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    DFCOV_NETNS_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/netns-team.sh"
    DFCOV_FLEET_CONFIG="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/fleet.xml")
  add_dependencies(test_processes_netns dfsim dfagent)
endif()
