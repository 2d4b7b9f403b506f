// The motor path from the bus up: arbitrary frames (any id, length, payload, stamp) interleaved
// with body commands, polls and the operator's start/stop/e-stop, fed to a robot base of two or
// four axes in velocity or torque mode. Beyond "no crash, no undefined behaviour" it checks what
// must hold whatever the drives send:
//  - every frame the firmware puts on the bus is one the codec itself accepts;
//  - no set-point exceeds the configured wheel limit or is not finite;
//  - odometry stays finite.
#include <cmath>
#include <cstdint>

#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/drive/odrive_sdo.hpp"
#include "dfcov/drive/robot_base.hpp"
#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

using namespace dfcov;

constexpr double kMaxSpeed_revps = 5.0;
constexpr double kMaxTorque_nm = 0.8;

drive::BaseGeometry geometry_of(bool mecanum) {
  drive::BaseGeometry g;
  if (mecanum) {
    g.kind = drive::BaseKind::mecanum;
    g.wheel_radius_m = 0.04;
    g.half_wheelbase_m = 0.15;
    g.half_track_m = 0.12;
  } else {
    g.kind = drive::BaseKind::differential;
    g.wheel_radius_m = 0.05;
    g.track_width_m = 0.3;
  }
  return g;
}

void check_outbox(const drive::FrameOutbox& outbox) {
  for (const can::Frame& frame : outbox.frames()) {
    if (can::command_of(frame) == can::kCommandRxSdo) {
      drive::SdoMessage sdo;
      fuzz::check(drive::decode_sdo(frame, sdo) == Status::ok, "an endpoint frame we send decodes");
      continue;
    }
    can::Message message;
    fuzz::check(can::decode(frame, message) == Status::ok, "a frame we send decodes");
    if (message.command == can::CommandId::set_input_vel) {
      fuzz::check(std::isfinite(message.input_velocity_revps), "a velocity set-point is finite");
      fuzz::check(std::fabs(static_cast<double>(message.input_velocity_revps)) <= kMaxSpeed_revps * (1.0 + 1e-6), "a velocity set-point is within max_speed_revps");
    }
    if (message.command == can::CommandId::set_input_torque) {
      fuzz::check(std::isfinite(message.input_torque_nm), "a torque set-point is finite");
      fuzz::check(std::fabs(static_cast<double>(message.input_torque_nm)) <= kMaxTorque_nm * (1.0 + 1e-6), "a torque set-point is within max_torque_nm");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  const std::uint8_t setup = in.take<std::uint8_t>();
  const bool mecanum = (setup & 1u) != 0;
  const bool torque = (setup & 2u) != 0;
  const drive::BaseGeometry geometry = geometry_of(mecanum);
  const std::size_t axis_count = mecanum ? 4 : 2;
  drive::AxisConfig axes[4];
  for (std::size_t i = 0; i < axis_count; ++i) {
    axes[i].node_id = static_cast<std::uint8_t>(i + 1);
    axes[i].max_speed_revps = kMaxSpeed_revps;
    axes[i].control_mode = torque ? drive::ControlMode::torque : drive::ControlMode::velocity;
    axes[i].max_torque_nm = kMaxTorque_nm;
    if ((setup & 4u) != 0) axes[i].watchdog_policy = drive::WatchdogPolicy::trust_drive_config;
  }
  drive::RobotBase base;
  fuzz::check(base.configure(geometry, Span<const drive::AxisConfig>(axes, axis_count)) == Status::ok, "the test base configures");

  double now_s = 0.0;
  drive::FrameOutbox outbox;
  (void)base.start(now_s);
  // Each step: an operation byte, then its operands.
  for (int step = 0; step < 4096 && !in.empty(); ++step) {
    const std::uint8_t op = in.take<std::uint8_t>();
    switch (op % 8) {
      case 0:
      case 1: {  // a frame from the bus, usually for one of our nodes
        can::Frame frame;
        const std::uint16_t raw_id = in.take<std::uint16_t>();
        frame.id = (op & 0x80u) != 0 ? raw_id : can::frame_id(static_cast<std::uint8_t>(1 + raw_id % 4),
                                                               static_cast<std::uint8_t>((raw_id >> 8) & 0x1Fu));
        frame.length = in.take<std::uint8_t>();
        frame.data = in.take<std::array<std::uint8_t, 8>>();
        (void)base.on_frame(frame, now_s);
        break;
      }
      case 2:
        (void)base.command_body_velocity(in.take_double(), in.take_double(), in.take_double());
        break;
      case 3:
        (void)base.command_body_wrench(in.take_double(), in.take_double(), in.take_double());
        break;
      case 4: {
        outbox.clear();
        (void)base.poll(now_s, outbox);
        check_outbox(outbox);
        break;
      }
      case 5:
        now_s += static_cast<double>(in.take<std::uint8_t>()) * 1e-3;  // 0 to 255 ms
        break;
      case 6: {
        const std::uint8_t which = in.take<std::uint8_t>() % 4;
        if (which == 0) (void)base.start(now_s);
        if (which == 1) (void)base.stop(now_s);
        if (which == 2) (void)base.estop(now_s);
        if (which == 3) (void)base.clear_errors_and_restart(now_s);
        break;
      }
      default:
        base.hold_still();
        break;
    }
    const Pose& pose = base.odometry();
    fuzz::check(std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.theta_rad), "odometry stays finite");
  }
  outbox.clear();
  (void)base.poll(now_s, outbox);
  check_outbox(outbox);
  return 0;
}
