# The robot processes' run-time set-up (firmware/runtime), Linux only.
if(TARGET dfcov_runtime)
  dfcov_add_test(NAME test_realtime_setup SOURCES test_realtime_setup.cpp LIBS dfcov_runtime dfcov_common LABELS unit)
  if(CMAKE_CROSSCOMPILING)
    target_compile_definitions(test_realtime_setup PRIVATE DFCOV_TEST_UNDER_EMULATOR=1)
  endif()
endif()
