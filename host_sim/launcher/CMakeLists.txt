# dflaunch (docs/launcher.md): the launcher for real robots. It sends a scenario's Mission and
# its retasks over DDS without the simulator, with dfsim's scenario loader and mission messages,
# and the operator's e-stops typed on its console. The id rule, the roster of robots heard and
# the console's lines and commands are plain C++ in dfcov_launcher_core (tested without DDS:
# tests/launcher); the program adds the link and the clock. An edge tool.

# Needs nothing but dfcov_common (the time base).
add_library(dfcov_launcher_core STATIC mission_id_choice.cpp robot_roster.cpp operator_command.cpp console_reader.cpp)
target_include_directories(dfcov_launcher_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dfcov_launcher_core PUBLIC dfcov_common)
dfcov_warnings(dfcov_launcher_core)

# operator_estops: the e-stops held and their confirmations (the agent's fault bits, the EStop type).
add_library(dfcov_launcher STATIC dds_environment.cpp launcher_link.cpp mission_plan.cpp operator_estops.cpp
                                  operator_console.cpp)
target_link_libraries(dfcov_launcher PUBLIC dfcov_launcher_core dfcov_sim_processes dfcov_dds_link)
dfcov_warnings(dfcov_launcher)

add_executable(dflaunch dflaunch_main.cpp)
target_link_libraries(dflaunch PRIVATE dfcov_launcher dfcov_runtime CLI11::CLI11 dfcov_version)
target_compile_definitions(dflaunch PRIVATE
  DFCOV_LAUNCHER_LOOPBACK_CONFIG="${DFCOV_CYCLONEDDS_CONFIG}"
  DFCOV_LAUNCHER_SECURE_CONFIG="${PROJECT_SOURCE_DIR}/config/cyclonedds-secure.xml")
dfcov_warnings(dflaunch)
