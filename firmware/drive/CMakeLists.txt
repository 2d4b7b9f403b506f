# Motor-axis drivers and the robot base: restricted, pure logic over decoded CAN frames. No
# sockets and no clock: frames come in with their receive time, frames to send go into a
# fixed-capacity outbox that the SocketCAN bus (firmware/can) drains.
add_library(dfcov_drive STATIC
  src/frame_outbox.cpp
  src/odrive_sdo.cpp
  src/axis_config.cpp
  src/axis_driver.cpp
  src/axis_driver_torque.cpp
  src/base_kinematics.cpp
  src/wheel_odometry.cpp
  src/robot_base.cpp
)
target_include_directories(dfcov_drive PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dfcov_drive PUBLIC dfcov_common)
dfcov_restricted(dfcov_drive)
