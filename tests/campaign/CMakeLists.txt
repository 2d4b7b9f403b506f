# Fault campaigns: DDS loss in process mode, randomised crowded starts (docs/faults.md).
# The scenario generator and the reader of a run's figures, shared by the tests and by
# scripts/safety-campaign.sh (through the program safety_campaign).
find_package(nlohmann_json REQUIRED)
add_library(dfcov_campaign STATIC crowded_start.cpp run_figures.cpp)
target_include_directories(dfcov_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dfcov_campaign PUBLIC nlohmann_json::nlohmann_json)
dfcov_warnings(dfcov_campaign)

add_executable(safety_campaign safety_campaign_main.cpp)
target_link_libraries(safety_campaign PRIVATE dfcov_campaign)
set_target_properties(safety_campaign PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
dfcov_warnings(safety_campaign)

# The campaign tests run dfsim through the process tests' support (tests/processes).
function(dfcov_campaign_uses_dfsim name)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/processes)
  target_compile_definitions(${name} PRIVATE
    DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
    DFCOV_CAMPAIGN_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    DFCOV_PROCESS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/processes/scenarios"
    DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endfunction()

# A CI-sized safety campaign in-process: 8 crowded starts at full speed with radio delay and loss.
dfcov_add_test(NAME test_safety_campaign SOURCES test_safety_campaign.cpp LIBS dfcov_campaign dfcov_common LABELS campaign sim)
set_tests_properties(test_safety_campaign PROPERTIES TIMEOUT 300)
dfcov_campaign_uses_dfsim(test_safety_campaign)
add_dependencies(test_safety_campaign dfsim)

# Process mode with ideal actuation (no CAN, natively) under Cyclone's own 20 % transmit loss.
if(TARGET dfcov_sim_processes AND TARGET dfagent)
  dfcov_add_test(NAME test_dds_loss SOURCES test_dds_loss.cpp LIBS dfcov_campaign dfcov_common LABELS campaign processes)
  set_property(TEST test_dds_loss APPEND PROPERTY ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV}")
  set_tests_properties(test_dds_loss PROPERTIES TIMEOUT 300)
  dfcov_campaign_uses_dfsim(test_dds_loss)
  add_dependencies(test_dds_loss dfsim dfagent)
  # Two crowded first-order starts of the safety campaign over the same lossy DDS.
  dfcov_add_test(NAME test_dds_loss_crowded SOURCES test_dds_loss_crowded.cpp LIBS dfcov_campaign dfcov_common
                 LABELS campaign processes)
  set_property(TEST test_dds_loss_crowded APPEND PROPERTY ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV}")
  set_tests_properties(test_dds_loss_crowded PROPERTIES TIMEOUT 300)
  dfcov_campaign_uses_dfsim(test_dds_loss_crowded)
  add_dependencies(test_dds_loss_crowded dfsim dfagent)
  # Robots with mass over the same lossy DDS: ideal actuation refuses them, so their drives run
  # in torque mode on vcan, one interface per agent, under run-with-vcan.sh (user-mode Linux when
  # this kernel has no CAN; the environment, CYCLONEDDS_URI included, goes in with the command).
  dfcov_add_test(NAME test_dds_loss_drift SOURCES test_dds_loss_drift.cpp LIBS dfcov_campaign dfcov_common
                 LABELS campaign processes RUNNER ${PROJECT_SOURCE_DIR}/scripts/run-with-vcan.sh)
  set_property(TEST test_dds_loss_drift APPEND PROPERTY ENVIRONMENT "DFCOV_VCAN_COUNT=3" "${DFCOV_CYCLONEDDS_ENV}")
  set_tests_properties(test_dds_loss_drift PROPERTIES TIMEOUT 600)
  dfcov_campaign_uses_dfsim(test_dds_loss_drift)
  add_dependencies(test_dds_loss_drift dfsim dfagent)
  # A crowded start with robots with mass over the same lossy DDS, drives on vcan likewise.
  dfcov_add_test(NAME test_dds_loss_crowded_mass SOURCES test_dds_loss_crowded_mass.cpp LIBS dfcov_campaign
                 dfcov_common LABELS campaign processes RUNNER ${PROJECT_SOURCE_DIR}/scripts/run-with-vcan.sh)
  set_property(TEST test_dds_loss_crowded_mass APPEND PROPERTY ENVIRONMENT "DFCOV_VCAN_COUNT=6" "${DFCOV_CYCLONEDDS_ENV}")
  set_tests_properties(test_dds_loss_crowded_mass PROPERTIES TIMEOUT 600)
  dfcov_campaign_uses_dfsim(test_dds_loss_crowded_mass)
  add_dependencies(test_dds_loss_crowded_mass dfsim dfagent)
endif()
