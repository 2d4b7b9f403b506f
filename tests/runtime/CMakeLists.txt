# The robot processes' run-time set-up (firmware/runtime), Linux only. Native builds only: under
# qemu's user-mode emulator (the cross presets' test runner) a forked child of this test spins
# for good, and locking memory there would also mean locking qemu's reservation of the guest's
# whole address space.
if(TARGET dfcov_runtime AND NOT CMAKE_CROSSCOMPILING)
  dfcov_add_test(NAME test_realtime_setup SOURCES test_realtime_setup.cpp LIBS dfcov_runtime dfcov_common LABELS unit)
  dfcov_add_test(NAME test_service_notify SOURCES test_service_notify.cpp LIBS dfcov_runtime LABELS unit)
endif()
