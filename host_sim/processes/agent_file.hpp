#pragma once
// The agent file (docs/processes.md, "The agent file") the simulator writes for every robot of
// a scenario: the robot's own configuration, its CAN base and its DDS domain. Gains, the task
// and the grid travel with the Mission instead.
#include <string>

#include "dfcov/drive/base_kinematics.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct AgentFileOptions {
  std::string can_interface;      // "<prefix><index>"
  std::uint32_t domain_id = 0;
  bool realtime = false;          // clock = "monotonic" instead of "lockstep"
  double neighbour_timeout_s = 1.0;
  std::uint64_t run_id = 0;       // the run's SimClock.run_id (docs/time-base.md)
};

// The base every agent of a dynamics gets: unicycle and dynamic unicycle → differential (nodes
// 1, 2), single and double integrator → mecanum (nodes 1..4); wheel radius 0.05 m, track 0.3 m,
// half wheelbase and half track 0.15 m.
drive::BaseGeometry base_geometry_for(ctrl::DynamicsKind dynamics);
// The wheel speed limit: the fastest wheel at full speed and full turn rate, with 50 % margin.
double max_wheel_revps_for(const AgentSpec& agent);
// Robots with mass (torque mode): the wheel torque limit. The largest force and torque the
// controller can ask, m·min(a_max, F_max/m) and J·min(α_max, τ_max/J) of its `body`, together
// in the worst direction, mapped to wheel torques by the drive layer's own map, with 50 % margin
// (the true plant's friction and a heavier true body take more than the model asks).
double max_wheel_torque_nm_for(const AgentSpec& agent);

std::string agent_file_text(const Scenario& scenario, const AgentSpec& agent, const AgentFileOptions& options);

// DIR/agents/agent_<id>.toml: where the agent file of that robot is written.
std::string agent_file_path(const std::string& out_dir, std::uint16_t agent_id);

}  // namespace dfcov::sim
