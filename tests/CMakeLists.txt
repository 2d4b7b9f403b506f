# Every test is a CMocka program run by ctest. Cross builds run them under qemu through
# CMAKE_CROSSCOMPILING_EMULATOR (set by the toolchain files).
find_path(CMOCKA_INCLUDE_DIR cmocka.h REQUIRED)
find_library(CMOCKA_LIBRARY cmocka REQUIRED)
add_library(dfcov_cmocka INTERFACE)
target_include_directories(dfcov_cmocka INTERFACE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(dfcov_cmocka INTERFACE ${CMOCKA_LIBRARY})

# dfcov_add_test(NAME name SOURCES a.cpp ... [LIBS lib ...] [LABELS label ...] [RUNNER cmd ...])
# Builds bin/tests/<name> and registers it with ctest under that name; RUNNER, if given, is a
# command that runs the program (scripts/run-with-vcan.sh for tests that need SocketCAN).
# threaded_tests: every test of the threaded code (label dds: the DDS link's I/O thread beside
# the agent's loop) that runs without CAN; the tsan preset builds only these.
add_custom_target(threaded_tests)
function(dfcov_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS;RUNNER" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  if("dds" IN_LIST T_LABELS AND NOT "vcan" IN_LIST T_LABELS)
    add_dependencies(threaded_tests ${T_NAME})
  endif()
  target_link_libraries(${T_NAME} PRIVATE dfcov_cmocka ${T_LIBS})
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/tests)
  dfcov_warnings(${T_NAME})
  # A bare target name (not a generator expression) lets CMake prepend the cross build's
  # emulator; a RUNNER takes the program's path instead.
  if(T_RUNNER)
    add_test(NAME ${T_NAME} COMMAND ${T_RUNNER} $<TARGET_FILE:${T_NAME}>)
  else()
    add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  endif()
  # CMocka's summary is what CI reads; keep it on stdout.
  set_tests_properties(${T_NAME} PROPERTIES
    ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp"
    LABELS "${T_LABELS}")
endfunction()

add_subdirectory(unit)
add_subdirectory(protocol)
add_subdirectory(drive)
add_subdirectory(fuzz)
add_subdirectory(install)
add_subdirectory(deploy)
add_subdirectory(runtime)
# The DDS link and the agent guard themselves (DFCOV_BUILD_DDS, dfcov_agent_core) and need no
# simulator, so the aarch64 cross build runs the part of them that suits qemu (their CMakeLists).
add_subdirectory(dds)
add_subdirectory(agent)
if(DFCOV_BUILD_HOST_SIM)
  add_subdirectory(sim_drives)
  add_subdirectory(vcan)
  add_subdirectory(scenario_format)
  add_subdirectory(plot)
  add_subdirectory(world)
  add_subdirectory(sim)
  add_subdirectory(processes)
  add_subdirectory(report)
  add_subdirectory(security)
  add_subdirectory(campaign)
  add_subdirectory(launcher)
  add_subdirectory(netns)
endif()
add_subdirectory(hil)
if(TARGET dfcov_python)
  add_subdirectory(python)
endif()
if(TARGET dfmonitor)
  add_subdirectory(monitor)
endif()

# Every program answers --version with its name, the version and the commit it was built from.
foreach(program dfsim dfagent dfdrives dfbase dfestop dfmonitor)
  if(TARGET ${program})
    add_test(NAME ${program}_version COMMAND ${program} --version)
    set_tests_properties(${program}_version PROPERTIES
      PASS_REGULAR_EXPRESSION "^${program} ${PROJECT_VERSION} \\(commit ([0-9a-f]+(-dirty)?|unknown)\\)"
      LABELS unit)
  endif()
endforeach()
# --help shows the defaults (two programs stand for all four: the same one line in each main).
if(TARGET dfsim)
  add_test(NAME dfsim_help_shows_defaults COMMAND dfsim run --help)
  set_tests_properties(dfsim_help_shows_defaults PROPERTIES
    PASS_REGULAR_EXPRESSION "--mode TEXT:{in-process,processes}=in-process" LABELS unit)
endif()
if(TARGET dfdrives)
  add_test(NAME dfdrives_help_shows_defaults COMMAND dfdrives --help)
  set_tests_properties(dfdrives_help_shows_defaults PROPERTIES
    PASS_REGULAR_EXPRESSION "--step-s FLOAT=0.001" LABELS unit)
endif()
