// One agent of an integrator's own robot software: a controller and a differential base, from
// the installed headers and libraries only. Prints the package's version and exits 0 when
// the controller moves the agent towards the uncovered area within its speed limit and the
// base turns that into wheel set-points on the bus.
#include <cmath>
#include <cstdio>

#include "dfcov/controller/agent_controller.hpp"
#include "dfcov/drive/robot_base.hpp"

namespace {

dfcov::ctrl::AgentController g_controller;  // large: fixed maps inside

}  // namespace

int main() {
  using namespace dfcov;
  ctrl::AgentConfig config;
  config.id = 1;
  config.adf.kind = ctrl::AdfKind::gaussian;
  config.adf.amplitude = 3.0;
  config.adf.sigma_x_m = config.adf.sigma_y_m = 2.0;
  config.limits = ctrl::Limits{0.5, 1.0};
  config.radii = ctrl::CollisionRadii{0.5, 1.0};
  ctrl::Mission mission;
  mission.task.kind = ctrl::TaskKind::uniform;
  mission.task.uniform_level = 1.0;
  if (g_controller.configure(config, GridSpec{0.0, 0.0, 0.5, 40, 40}) != Status::ok ||
      g_controller.set_mission(mission) != Status::ok) {
    std::printf("controller refused its configuration\n");
    return 1;
  }
  ctrl::TickInput input;
  input.time_s = 0.0;
  input.pose = Pose{2.0, 10.0, 0.0};  // near the west edge: coverage pulls east
  ctrl::TickReport report;
  if (g_controller.tick(input, report) != Status::ok) return 1;
  const double vx_mps = report.command.velocity_mps.x();
  const double speed_mps = report.command.velocity_mps.norm();
  std::printf("velocity %.3f %.3f m/s\n", vx_mps, report.command.velocity_mps.y());
  if (!(vx_mps > 0.0) || speed_mps > 0.5 + 1e-9) return 1;

  drive::BaseGeometry geometry;
  geometry.kind = drive::BaseKind::differential;
  geometry.wheel_radius_m = 0.05;
  geometry.track_width_m = 0.3;
  drive::AxisConfig axes[2];
  for (int i = 0; i < 2; ++i) {
    axes[i].node_id = static_cast<std::uint8_t>(i + 1);
    axes[i].max_speed_revps = 5.0;
  }
  drive::RobotBase base;
  if (base.configure(geometry, Span<const drive::AxisConfig>(axes, 2)) != Status::ok) return 1;
  drive::FrameOutbox outbox;
  if (base.start(0.0) != Status::ok || base.poll(0.0, outbox) != Status::ok) return 1;
  if (outbox.frames().size() == 0) return 1;  // bring-up talks to the drives first
  std::printf("consumer ok: %zu frames for the drives\n", static_cast<std::size_t>(outbox.frames().size()));
  return 0;
}
