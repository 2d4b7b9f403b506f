# The agent (firmware/agent). Unit tests (label unit;agent) need neither DDS nor CAN; the loop
# and process tests (dds;agent) run over Cyclone on the loopback configuration, each on a
# private domain (tests/dds/dds_test_support.hpp), with ideal actuation (no vcan).
if(TARGET dfcov_agent_core)
  dfcov_add_test(NAME test_agent_neighbour_table SOURCES test_neighbour_table.cpp
                 LIBS dfcov_agent_core LABELS unit agent)
  dfcov_add_test(NAME test_agent_raster_assembler SOURCES test_raster_assembler.cpp
                 LIBS dfcov_agent_core LABELS unit agent)
  dfcov_add_test(NAME test_agent_file SOURCES test_agent_file.cpp
                 LIBS dfcov_agent_file LABELS unit agent)
  dfcov_add_test(NAME test_agent_mission_decoder SOURCES test_mission_decoder.cpp
                 LIBS dfcov_agent_io LABELS unit agent)
  dfcov_add_test(NAME test_agent_wire_values SOURCES test_wire_values.cpp
                 LIBS dfcov_agent_io LABELS unit agent)
  dfcov_add_test(NAME test_agent_connectivity_conversions SOURCES test_connectivity_conversions.cpp
                 LIBS dfcov_agent_io LABELS unit agent)
  dfcov_add_test(NAME test_agent_obstacle_conversions SOURCES test_obstacle_conversions.cpp
                 LIBS dfcov_agent_io LABELS unit agent)
  dfcov_add_test(NAME test_agent_round_holdback SOURCES test_round_holdback.cpp
                 LIBS dfcov_agent_core LABELS unit agent)
  dfcov_add_test(NAME test_agent_file_drift SOURCES test_agent_file_drift.cpp
                 LIBS dfcov_agent_file LABELS unit agent)
  dfcov_add_test(NAME test_agent_base_motion SOURCES test_agent_base_motion.cpp
                 LIBS dfcov_agent_core LABELS unit agent)
  dfcov_add_test(NAME test_agent_drive_status SOURCES test_drive_status.cpp
                 LIBS dfcov_agent_io LABELS unit agent)

  # dfcov_add_agent_dds_test(NAME name SOURCES ... [LIBS ...]): + the loopback configuration.
  function(dfcov_add_agent_dds_test)
    cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
    dfcov_add_test(NAME ${T_NAME} SOURCES ${T_SOURCES} LIBS ${T_LIBS} LABELS dds agent)
    target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds ${PROJECT_SOURCE_DIR}/tests/vcan)
    get_test_property(${T_NAME} ENVIRONMENT _env)
    set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${_env};${DFCOV_CYCLONEDDS_ENV}" TIMEOUT 120)
  endfunction()

  dfcov_add_agent_dds_test(NAME test_agent_loop_allocation
                           SOURCES test_agent_loop_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/dds/thread_counting_allocator.cpp
                           ${PROJECT_SOURCE_DIR}/tests/support/heap_interposer.cpp
                           LIBS dfcov_agent_loop)
  dfcov_add_agent_dds_test(NAME test_agent_consensus_rounds SOURCES test_agent_consensus_rounds.cpp
                           LIBS dfcov_agent_loop)
  dfcov_add_agent_dds_test(NAME test_agent_holds SOURCES test_agent_holds.cpp LIBS dfcov_agent_loop)
  dfcov_add_agent_dds_test(NAME test_agent_time_base SOURCES test_agent_time_base.cpp LIBS dfcov_agent_loop)
  dfcov_add_agent_dds_test(NAME test_agent_cadence SOURCES test_agent_cadence.cpp LIBS dfcov_agent_loop)
  # The loop tests above run in the cross build under qemu too (the loop and its DDS link on the
  # target's libddsc). The process tests are native only: under qemu a test cannot start the
  # aarch64 dfagent as its child (the kernel runs a foreign ELF only through binfmt_misc, which a
  # build machine need not have set up); tests/hil runs the cross-built dfagent among native ones.
  if(NOT CMAKE_CROSSCOMPILING)
    dfcov_add_agent_dds_test(NAME test_dfagent_process SOURCES test_dfagent_process.cpp LIBS dfcov_dds_link)
    target_compile_definitions(test_dfagent_process PRIVATE DFAGENT_PATH="$<TARGET_FILE:dfagent>")
    add_dependencies(test_dfagent_process dfagent)
    dfcov_add_agent_dds_test(NAME test_dfagent_estop SOURCES test_dfagent_estop.cpp LIBS dfcov_dds_link dfcov_agent_core)
    target_compile_definitions(test_dfagent_estop PRIVATE DFAGENT_PATH="$<TARGET_FILE:dfagent>"
                                                          DFESTOP_PATH="$<TARGET_FILE:dfestop>")
    add_dependencies(test_dfagent_estop dfagent dfestop)
  endif()
endif()

# With drives: dfagent over vcan (scripts/run-with-vcan.sh) against the emulated drives (dfdrives).
if(TARGET dfcov_agent_core AND TARGET dfdrives)
  dfcov_add_test(NAME test_dfagent_can SOURCES test_dfagent_can.cpp LIBS dfcov_dds_link dfcov_agent_core
                 LABELS vcan dds agent RUNNER ${PROJECT_SOURCE_DIR}/scripts/run-with-vcan.sh)
  target_include_directories(test_dfagent_can PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds ${PROJECT_SOURCE_DIR}/tests/vcan)
  target_compile_definitions(test_dfagent_can PRIVATE DFAGENT_PATH="$<TARGET_FILE:dfagent>"
                                                      DFDRIVES_PATH="$<TARGET_FILE:dfdrives>")
  add_dependencies(test_dfagent_can dfagent dfdrives)
  get_test_property(test_dfagent_can ENVIRONMENT _env)
  set_tests_properties(test_dfagent_can PROPERTIES
    ENVIRONMENT "${_env};${DFCOV_CYCLONEDDS_ENV};DFCOV_VCAN_COUNT=1" TIMEOUT 180)
endif()

# The loop's allocation proof with drives: AgentLoop on its monotonic timer over vcan against the
# emulated drives (DriveBank, in the test's process), a peer's DdsLink, an EStop, a silent drive.
if(TARGET dfcov_agent_loop AND TARGET dfcov_sim_drives)
  dfcov_add_test(NAME test_agent_loop_allocation_can
                 SOURCES test_agent_loop_allocation_can.cpp ${PROJECT_SOURCE_DIR}/tests/dds/thread_counting_allocator.cpp
                 ${PROJECT_SOURCE_DIR}/tests/support/heap_interposer.cpp
                 LIBS dfcov_agent_loop dfcov_sim_drives dfcov_runtime
                 LABELS dds agent vcan RUNNER ${PROJECT_SOURCE_DIR}/scripts/run-with-vcan.sh)
  target_include_directories(test_agent_loop_allocation_can PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds
                             ${PROJECT_SOURCE_DIR}/tests/vcan ${PROJECT_SOURCE_DIR}/host_sim)
  get_test_property(test_agent_loop_allocation_can ENVIRONMENT _env)
  set_tests_properties(test_agent_loop_allocation_can PROPERTIES
    ENVIRONMENT "${_env};${DFCOV_CYCLONEDDS_ENV};DFCOV_VCAN_COUNT=1" TIMEOUT 180)
endif()
