add_subdirectory(controller)
# Motor-axis drivers and the robot base: restricted, pure logic over CAN frames.
add_subdirectory(drive)
# The SocketCAN bus (Linux only): an edge library, never linked into the controller.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_subdirectory(can)
  add_subdirectory(runtime)
  add_subdirectory(tools)
endif()
# The agent process (dfagent): needs the DDS link.
if(DFCOV_BUILD_DDS AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_subdirectory(agent)
  # dfmonitor, the operator's live view of a fleet on a DDS domain.
  add_subdirectory(monitor)
endif()
