#pragma once
// One robot of the world in process mode: its emulated drives on its own SocketCAN bus and the
// true pose, integrated from the motors' wheel velocities (docs/processes.md, "Plant from the
// drives"). Simulated time throughout: the bus only carries frames.
#include <string>

#include "can/bus_frame_sink.hpp"
#include "dfcov/can_bus/socketcan_bus.hpp"
#include "dfcov/common/geometry.hpp"
#include "dfcov/drive/base_kinematics.hpp"
#include "drives/drive_bank.hpp"

namespace dfcov::sim {

struct RobotPlantConfig {
  std::string interface_name;
  drive::BaseGeometry geometry{};
  double max_wheel_revps = 20.0;
  Pose start{};
  double substep_s = 0.001;
};

class RobotPlant {
 public:
  RobotPlant() : sink_(bus_) {}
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

  const Pose& pose() const { return pose_; }
  const DriveBank& drives() const { return bank_; }
  double clock_s() const { return clock_s_; }
  std::uint64_t send_failures() const { return sink_.send_failures(); }

 private:
  void integrate(double dt_s);

  RobotPlantConfig config_{};
  can_bus::SocketCanBus bus_{};
  BusFrameSink sink_;
  DriveBank bank_{};
  Pose pose_{};
  double clock_s_ = 0.0;
};

}  // namespace dfcov::sim
