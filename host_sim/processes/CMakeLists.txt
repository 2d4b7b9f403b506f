# The process mode of dfsim (docs/processes.md): the world side of agents that run as their
# own dfagent processes over DDS and SocketCAN. Linux with the DDS link only.
add_library(dfcov_sim_processes STATIC
  agent_file.cpp
  agent_process.cpp
  can_runner.cpp
  connectivity_watch.cpp
  mission_message.cpp
  outbox_writes.cpp
  process_runner.cpp
  process_summary.cpp
  secure_setup.cpp
  robot_plant.cpp
  wheel_wrench.cpp
  world_link.cpp
)
target_include_directories(dfcov_sim_processes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dfcov_sim_processes
  PUBLIC dfcov_sim dfcov_sim_drives dfcov_sim_plant dfcov_socketcan dfcov_dds_link dfcov_agent_io dfcov_runtime
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(dfcov_sim_processes PRIVATE
  DFCOV_SIM_CYCLONEDDS_URI="${DFCOV_CYCLONEDDS_URI}"
  DFCOV_SIM_SECURE_CONFIG="${PROJECT_SOURCE_DIR}/config/cyclonedds-secure.xml")
dfcov_warnings(dfcov_sim_processes)
