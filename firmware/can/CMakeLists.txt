# The pure half of the CAN bus (error-frame interpretation, the bounded transmit queue) is
# restricted and cross-builds; the socket half is an edge library for Linux processes.
add_library(dfcov_can_core STATIC src/bus_health.cpp src/tx_queue.cpp)
target_include_directories(dfcov_can_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfcov_can_core PUBLIC dfcov_common)
dfcov_restricted(dfcov_can_core)

add_library(dfcov_socketcan STATIC src/socketcan_bus.cpp src/drive_bus_link.cpp)
target_link_libraries(dfcov_socketcan PUBLIC dfcov_can_core dfcov_drive)
dfcov_warnings(dfcov_socketcan)
