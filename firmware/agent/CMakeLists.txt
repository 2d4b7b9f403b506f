# The agent (docs/agent.md): a restricted core (neighbour table, input rules, raster assembly,
# settings), the DDS-message side (conversions, mission decoding, the loop) and dfagent.
add_library(dfcov_agent_core STATIC
  src/agent_settings.cpp
  src/base_motion.cpp
  src/input_verdict.cpp
  src/neighbour_table.cpp
  src/raster_assembler.cpp
  src/round_holdback.cpp
)
target_include_directories(dfcov_agent_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfcov_agent_core PUBLIC dfcov_controller dfcov_common dfcov_drive)  # drive: AxisConfig defaults in the settings
# The settings hold runtime::RealtimeSettings: a header of plain values, no runtime code.
target_include_directories(dfcov_agent_core PUBLIC ${PROJECT_SOURCE_DIR}/firmware/runtime/include)
dfcov_restricted(dfcov_agent_core)

# Needs dfcov.h (the generated DDS types); ordinary C++.
add_library(dfcov_agent_io STATIC src/conversions.cpp src/connectivity_conversions.cpp src/scan_conversions.cpp
                           src/mission_decoder.cpp src/drive_status.cpp src/status_news.cpp)
target_link_libraries(dfcov_agent_io PUBLIC dfcov_agent_core dfcov_idl)
dfcov_warnings(dfcov_agent_io)

add_library(dfcov_agent_loop STATIC src/agent_loop.cpp src/agent_loop_inputs.cpp src/agent_loop_connectivity.cpp)
target_link_libraries(dfcov_agent_loop PUBLIC dfcov_agent_io dfcov_dds_link dfcov_socketcan dfcov_drive)
dfcov_warnings(dfcov_agent_loop)

find_package(tomlplusplus REQUIRED)
add_library(dfcov_agent_file STATIC src/agent_file.cpp src/agent_file_connectivity.cpp src/agent_file_obstacles.cpp
                            src/agent_file_drift.cpp)
target_link_libraries(dfcov_agent_file PUBLIC dfcov_agent_core PRIVATE tomlplusplus::tomlplusplus dfcov_edge_text)
dfcov_warnings(dfcov_agent_file)

find_package(CLI11 REQUIRED)
add_executable(dfagent src/dfagent_main.cpp)
target_link_libraries(dfagent PRIVATE dfcov_agent_loop dfcov_agent_file dfcov_runtime CLI11::CLI11 dfcov_version)
dfcov_warnings(dfagent)

# The operator's e-stop over DDS (one robot or all); it needs only the link.
add_executable(dfestop src/dfestop_main.cpp)
target_link_libraries(dfestop PRIVATE dfcov_dds_link dfcov_agent_core CLI11::CLI11 dfcov_version)  # core: fault_bits.hpp
dfcov_warnings(dfestop)
