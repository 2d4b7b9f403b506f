# Tests of the restricted motor-axis driver and robot base (firmware/drive). Pure logic over CAN
# frames in simulated time: no files, threads or sockets, so they also run cross-built under qemu.
# A fake drive (fake_drive.hpp) answers the real AxisDriver/RobotBase.
dfcov_add_test(NAME test_frame_outbox SOURCES test_frame_outbox.cpp LIBS dfcov_drive LABELS unit drive)
dfcov_add_test(NAME test_axis_driver SOURCES test_axis_driver.cpp LIBS dfcov_drive LABELS unit drive)
dfcov_add_test(NAME test_robot_base SOURCES test_robot_base.cpp LIBS dfcov_drive LABELS unit drive)
# Two drives on one node id, or a node babbling with a drive's ids: node_conflict.
dfcov_add_test(NAME test_node_conflict SOURCES test_node_conflict.cpp LIBS dfcov_drive LABELS unit drive)
dfcov_add_test(NAME test_base_kinematics SOURCES test_base_kinematics.cpp LIBS dfcov_drive LABELS unit drive)
dfcov_add_test(NAME test_wheel_odometry SOURCES test_wheel_odometry.cpp LIBS dfcov_drive LABELS unit drive)
# Torque mode: the axis driver, the base's wrench commands and the wrench → wheel torque map.
dfcov_add_test(NAME test_axis_driver_torque SOURCES test_axis_driver_torque.cpp LIBS dfcov_drive LABELS unit drive)
dfcov_add_test(NAME test_robot_base_torque SOURCES test_robot_base_torque.cpp LIBS dfcov_drive LABELS unit drive)
dfcov_add_test(NAME test_wheel_torques SOURCES test_wheel_torques.cpp LIBS dfcov_drive LABELS unit drive)
# The watchdog step's endpoint frames through the kernel-side transmit queue (firmware/can).
dfcov_add_test(NAME test_tx_queue_endpoints SOURCES test_tx_queue_endpoints.cpp LIBS dfcov_drive dfcov_can_core
               LABELS unit drive)

# Link-level proof of the restricted rules for the drive library, as for the controller
# (tests/unit/check_symbols.sh): dfcov_common is passed too because the drive layer calls its codec.
set(_dfcov_drive_symbol_check_options "")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(_dfcov_drive_symbol_check_options --allow-sanitizer-runtime)
endif()
add_test(NAME check_drive_symbols
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/unit/check_symbols.sh ${_dfcov_drive_symbol_check_options}
                 ${CMAKE_NM} $<TARGET_FILE:dfcov_drive> $<TARGET_FILE:dfcov_common>)
set_tests_properties(check_drive_symbols PROPERTIES LABELS "unit;drive;rules")
