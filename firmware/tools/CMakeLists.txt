# Firmware processes. dfbase needs only the CAN path; dfagent (the full robot) lives with the DDS link.
find_package(CLI11 QUIET)
if(CLI11_FOUND)
  add_executable(dfbase dfbase_main.cpp)
  target_link_libraries(dfbase PRIVATE dfcov_socketcan dfcov_agent_core dfcov_runtime CLI11::CLI11 dfcov_version)  # core: CanSettings, the one mapping to the drives
  dfcov_warnings(dfbase)
endif()
