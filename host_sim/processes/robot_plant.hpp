#pragma once
// One robot of the world in process mode: its emulated drives on its own SocketCAN bus and the
// true pose (docs/processes.md, "Plant from the drives"). Simulated time throughout: the bus
// only carries frames.
//
// Velocity mode (first-order robots): the pose is integrated from the motors' wheel velocities.
// Torque mode (robots with mass, docs/processes.md "Robots with mass"): the drives' applied
// wheel torques push a true body (world/drift_plant.hpp, with the scenario's `plant`), and the
// body's motion is handed back to the drives as their wheels' motion, so the encoders report it.
#include <array>
#include <string>

#include "can/bus_frame_sink.hpp"
#include "dfcov/can_bus/socketcan_bus.hpp"
#include "dfcov/common/geometry.hpp"
#include "dfcov/controller/decide/second_order.hpp"
#include "dfcov/drive/base_kinematics.hpp"
#include "drives/drive_bank.hpp"
#include "world/drift_plant.hpp"

namespace dfcov::sim {

struct RobotPlantConfig {
  std::string interface_name;
  drive::BaseGeometry geometry{};
  double max_wheel_revps = 20.0;
  Pose start{};
  double substep_s = 0.001;
  // Torque mode: the robot's dynamics (double_integrator or dynamic_unicycle), its true body,
  // its velocity at t = 0 (world frame) and the agent's wheel torque limit.
  bool torque_mode = false;
  ctrl::DynamicsKind dynamics = ctrl::DynamicsKind::single_integrator;
  PlantParams plant{};
  ctrl::Velocity start_velocity{};
  double max_wheel_torque_nm = 0.0;
};

class RobotPlant {
 public:
  RobotPlant() : sink_(bus_, /*batched=*/true) {}
  RobotPlant(const RobotPlant&) = delete;
  RobotPlant& operator=(const RobotPlant&) = delete;

  // Opens the bus (unfiltered: the drives hear every command) and powers the drives up at 0.
  // Empty on success, else what failed.
  std::string open(const RobotPlantConfig& config);

  // Everything the robot has sent since the last call, handed to the drives at now_s.
  std::size_t receive_commands(double now_s);
  // Drives and pose from the plant's clock to until_s in sub-steps; the drives' frames go out
  // on the bus as they fall due.
  void advance(double until_s);

  const Pose& pose() const { return torque_mode() ? body_.pose : pose_; }
  // Torque mode: the true body's world-frame velocity.
  const PlantState& body() const { return body_; }
  bool torque_mode() const { return config_.torque_mode; }
  // Torque mode: the largest |wheel torque| any drive applied so far [N·m].
  double peak_wheel_torque_nm() const { return peak_wheel_torque_nm_; }
  // Torque mode: simulated time each drive (configuration order) spent in closed-loop torque
  // control, the rest being bring-up, holds, brakes and idle.
  double torque_control_s(std::size_t axis) const { return axis < torque_control_s_.size() ? torque_control_s_[axis] : 0.0; }
  const DriveBank& drives() const { return bank_; }
  double clock_s() const { return clock_s_; }
  std::uint64_t send_failures() const { return sink_.send_failures(); }

 private:
  void integrate(double dt_s);
  // Torque mode: the body over dt_s under the wheel torques applied at its start.
  void integrate_body(double dt_s);
  // Torque mode: the wheels' motion of the body now, set on the drives.
  // Torque mode: the wheels' motion of the body now (positions advanced over dt_s), set on the
  // drives.
  void set_wheel_motion(double dt_s);

  RobotPlantConfig config_{};
  can_bus::SocketCanBus bus_{};
  BusFrameSink sink_;
  DriveBank bank_{};
  Pose pose_{};
  PlantState body_{};
  drive::WheelValues wheel_position_rev_{};  // torque mode: wheel frame, integrated from the body
  drive::WheelValues wheel_revps_{};         // torque mode: wheel frame, the body's, at the clock
  double peak_wheel_torque_nm_ = 0.0;
  std::array<double, kMaxAxesPerRobot> torque_control_s_{};
  double clock_s_ = 0.0;
};

}  // namespace dfcov::sim
