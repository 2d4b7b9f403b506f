# Clocks and periodic loops of the firmware's processes (Linux; edge code, not restricted).
add_library(dfcov_runtime STATIC src/monotonic_clock.cpp src/periodic_timer.cpp src/realtime_setup.cpp
                                 src/synchronised_clock.cpp)
# systemd's notification protocol (READY, WATCHDOG, STOPPING) for robots run as services.
target_sources(dfcov_runtime PRIVATE src/service_notify.cpp)
target_include_directories(dfcov_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfcov_runtime PUBLIC dfcov_common)
dfcov_warnings(dfcov_runtime)
