# Tests on real SocketCAN. Each program runs through scripts/run-with-vcan.sh: natively where the
# kernel has CAN, otherwise inside user-mode Linux (about 4 s to boot). Never skipped.
set(DFCOV_VCAN_RUNNER ${PROJECT_SOURCE_DIR}/scripts/run-with-vcan.sh)

# dfcov_add_vcan_test(NAME name SOURCES ... LIBS ... [INTERFACES n])
function(dfcov_add_vcan_test)
  cmake_parse_arguments(T "" "NAME;INTERFACES" "SOURCES;LIBS" ${ARGN})
  if(NOT T_INTERFACES)
    set(T_INTERFACES 2)
  endif()
  dfcov_add_test(NAME ${T_NAME} SOURCES ${T_SOURCES} LIBS ${T_LIBS} LABELS vcan
                 RUNNER ${DFCOV_VCAN_RUNNER})
  set_property(TEST ${T_NAME} APPEND PROPERTY ENVIRONMENT "DFCOV_VCAN_COUNT=${T_INTERFACES}")
endfunction()

dfcov_add_vcan_test(NAME test_socketcan_bus SOURCES test_socketcan_bus.cpp LIBS dfcov_socketcan)

# The motor path end to end: firmware base + bus against the emulated drives, and the firmware
# as a process (dfbase) for the watchdog test.
dfcov_add_vcan_test(NAME test_drive_path SOURCES test_drive_path.cpp
                    LIBS dfcov_socketcan dfcov_runtime INTERFACES 1)
target_compile_definitions(test_drive_path PRIVATE DFCOV_DFDRIVES_PATH="$<TARGET_FILE:dfdrives>"
                                                   DFCOV_DFBASE_PATH="$<TARGET_FILE:dfbase>")
add_dependencies(test_drive_path dfdrives dfbase)

# Torque mode end to end: the firmware base and the emulated drives (torque motor model,
# readbacks on) in this one process, each on its own socket of the same vcan interface.
dfcov_add_vcan_test(NAME test_torque_path SOURCES test_torque_path.cpp
                    LIBS dfcov_socketcan dfcov_runtime dfcov_sim_drives INTERFACES 1)
target_include_directories(test_torque_path PRIVATE ${PROJECT_SOURCE_DIR}/host_sim)

# CAN fault campaigns end to end: a second drive on one node id, a flooding drive (under id 0
# and under its own heartbeat id), and the bounded receive side.
dfcov_add_vcan_test(NAME test_can_faults SOURCES test_can_faults.cpp
                    LIBS dfcov_socketcan dfcov_runtime INTERFACES 1)
target_compile_definitions(test_can_faults PRIVATE DFCOV_DFDRIVES_PATH="$<TARGET_FILE:dfdrives>")
add_dependencies(test_can_faults dfdrives)

# The user-space clock scripts/run-with-vcan.sh preloads inside user-mode Linux
# (docs/processes.md), preloaded into a test program and run through the script like the tests
# above. x86-64 only (the time-stamp counter), and never beside a sanitizer's runtime, which must
# be the first library loaded.
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "x86_64" AND NOT CMAKE_CROSSCOMPILING AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  find_package(Threads REQUIRED)
  add_library(dfcov_uml_clock MODULE ${PROJECT_SOURCE_DIR}/scripts/lib/uml-clock.c)
  target_compile_options(dfcov_uml_clock PRIVATE -Wall -Wextra -Werror)
  dfcov_add_vcan_test(NAME test_uml_clock SOURCES test_uml_clock.cpp LIBS dfcov_common ${CMAKE_DL_LIBS} Threads::Threads INTERFACES 1)
  add_dependencies(test_uml_clock dfcov_uml_clock)
  set_property(TEST test_uml_clock APPEND PROPERTY ENVIRONMENT "LD_PRELOAD=$<TARGET_FILE:dfcov_uml_clock>")
endif()
