# Clocks and periodic loops of the firmware's processes (Linux; edge code, not restricted).
add_library(dfcov_runtime STATIC src/monotonic_clock.cpp src/periodic_timer.cpp src/realtime_setup.cpp)
target_include_directories(dfcov_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
dfcov_warnings(dfcov_runtime)
