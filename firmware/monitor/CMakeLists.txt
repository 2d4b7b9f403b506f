# dfmonitor (docs/monitor.md): an operator's live view of a fleet on a DDS domain. The table,
# silence, speed and formatting are plain C++ in dfcov_monitor_core (tested without DDS); the
# program adds the link and the terminal. An edge tool: ordinary C++.
add_library(dfcov_monitor_core STATIC
  src/fields.cpp
  src/frame_format.cpp
  src/names.cpp
  src/pose_speed.cpp
  src/robot_table.cpp
  src/screen.cpp
)
target_include_directories(dfcov_monitor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfcov_monitor_core PUBLIC dfcov_agent_core)  # fault_bits.hpp: the fault names
dfcov_warnings(dfcov_monitor_core)

find_package(CLI11 REQUIRED)
add_executable(dfmonitor src/dfmonitor_main.cpp src/from_msg.cpp)
target_link_libraries(dfmonitor PRIVATE dfcov_monitor_core dfcov_dds_link CLI11::CLI11 dfcov_version)
# The default --config: the loopback file every launcher uses (idl/CMakeLists.txt).
target_compile_definitions(dfmonitor PRIVATE DFCOV_MONITOR_DEFAULT_CONFIG="${DFCOV_CYCLONEDDS_CONFIG}"
                                             DFCOV_MONITOR_SECURE_CONFIG="${PROJECT_SOURCE_DIR}/config/cyclonedds-secure.xml")
dfcov_warnings(dfmonitor)
