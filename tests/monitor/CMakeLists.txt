# dfmonitor (firmware/monitor, docs/monitor.md). The table test needs no DDS (label unit); the
# fleet test runs dfmonitor in a pseudo-terminal against a real process-mode run with ideal
# actuation (DDS on the loopback configuration, no CAN: label dds).
dfcov_add_test(NAME test_monitor_table SOURCES test_monitor_table.cpp LIBS dfcov_monitor_core LABELS unit monitor)

if(TARGET dfsim AND TARGET dfagent)
  dfcov_add_test(NAME test_monitor_fleet SOURCES test_monitor_fleet.cpp LIBS dfcov_common util LABELS dds monitor)
  target_compile_definitions(test_monitor_fleet PRIVATE
    DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
    DFCOV_DFMONITOR_PATH="$<TARGET_FILE:dfmonitor>"
    DFCOV_MONITOR_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/scenarios/monitor_fleet.toml")
  add_dependencies(test_monitor_fleet dfsim dfagent dfmonitor)
  set_property(TEST test_monitor_fleet APPEND PROPERTY ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV}")
  set_tests_properties(test_monitor_fleet PROPERTIES TIMEOUT 180)
endif()
