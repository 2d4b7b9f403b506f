#include "processes/agent_file.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "dfcov/agent/agent_settings.hpp"
#include "dfcov/agent/drift_fields.hpp"
#include "dfcov/agent/obstacle_fields.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"

namespace dfcov::sim {

namespace {

constexpr double kWheelRadius_m = 0.05;
constexpr double kTrackWidth_m = 0.30;
constexpr double kHalfWheelbase_m = 0.15;
constexpr double kHalfTrack_m = 0.15;
constexpr double kWheelSpeedMargin = 1.5;
constexpr double kWheelTorqueMargin = 1.5;
constexpr double kPi = 3.14159265358979323846;

const char* adf_kind_name(ctrl::AdfKind kind) {
  switch (kind) {
    case ctrl::AdfKind::field_of_view: return "field_of_view";
    case ctrl::AdfKind::polynomial: return "polynomial";
    case ctrl::AdfKind::gaussian: break;
  }
  return "gaussian";
}

const char* steering_name(ctrl::Steering steering) {
  switch (steering) {
    case ctrl::Steering::direct: return "direct";
    case ctrl::Steering::look_ahead: return "look_ahead";
    case ctrl::Steering::automatic: break;
  }
  return "automatic";
}

bool is_differential(ctrl::DynamicsKind dynamics) {
  return agent::base_kind_for(dynamics) == agent::BaseKindSetting::differential;
}
bool is_unicycle(const AgentSpec& agent) { return is_differential(agent.config.dynamics); }

// [robot]'s second-order keys, from agent::kDriftFields (the table the agent reads them by):
// the limits as keys, the rest as inline tables; an unbounded force or torque limit left out.
void write_drift(std::ostream& o, const ctrl::AgentConfig& c, bool second_order) {
  o << "law = \"" << agent::kLawNames[static_cast<std::size_t>(c.law)] << "\"\n";
  for (const agent::DriftField& f : agent::kDriftFields) {
    if (f.group[0] != '\0' || !second_order) continue;
    const double v = agent::value_of(f, c);
    if (std::isfinite(v)) o << f.key << " = " << v << "\n";
  }
  for (const char* group : agent::kDriftGroups) {
    const bool applies = second_order || std::string(group) == "resources";
    if (!applies) continue;
    o << group << " = {";
    const char* sep = " ";
    for (const agent::DriftField& f : agent::kDriftFields) {
      if (std::string(f.group) != group) continue;
      o << sep << f.key << " = " << agent::value_of(f, c);
      sep = ", ";
    }
    o << " }\n";
  }
}

// Every real-valued key from ctrl::kConnectivityRealFields, the table the agent reads them by.
void write_connectivity(std::ostream& o, const ctrl::ConnectivityParams& p) {
  o << "[connectivity]\nenabled = " << (p.enabled ? "true" : "false") << "\nleader = " << (p.leader ? "true" : "false")
    << "\nteam_size = " << p.team_size << "\nrounds_per_period = " << p.rounds_per_period << "\n";
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) o << f.key << " = " << p.*f.member << "\n";
}

// Every key from agent::kObstacleFields, the table the agent reads them by.
void write_obstacles(std::ostream& o, const ctrl::ObstacleParams& p) {
  o << "[obstacles]\n";
  for (const agent::ObstacleField& f : agent::kObstacleFields) o << f.key << " = " << agent::value_of(f, p) << "\n";
}

// Every agent waits until it has heard all the others before it moves (docs/agent.md, "Waiting
// for the team"). In a team larger than one agent's neighbour table, for as many as fit.
std::size_t others_to_wait_for(const Scenario& scenario) {
  const std::size_t others = scenario.agents.empty() ? 0 : scenario.agents.size() - 1;
  return std::min<std::size_t>(others, agent::kMaxWaitForNeighbours);
}

}  // namespace

drive::BaseGeometry base_geometry_for(ctrl::DynamicsKind dynamics) {
  drive::BaseGeometry g;
  g.kind = is_differential(dynamics) ? drive::BaseKind::differential : drive::BaseKind::mecanum;
  g.wheel_radius_m = kWheelRadius_m;
  g.track_width_m = kTrackWidth_m;
  g.half_wheelbase_m = kHalfWheelbase_m;
  g.half_track_m = kHalfTrack_m;
  return g;
}

double max_wheel_revps_for(const AgentSpec& agent) {
  const ctrl::Limits& l = agent.config.limits;
  const double circumference_m = 2.0 * kPi * kWheelRadius_m;
  // Differential: v ± ω·track/2. Mecanum: |vx| + |vy| + (a + b)|ω|, |vx| + |vy| ≤ √2·speed.
  const double rim_mps = is_unicycle(agent)
                             ? l.max_speed_mps + l.max_turn_radps * 0.5 * kTrackWidth_m
                             : std::sqrt(2.0) * l.max_speed_mps + l.max_turn_radps * (kHalfWheelbase_m + kHalfTrack_m);
  return std::ceil(kWheelSpeedMargin * rim_mps / circumference_m);
}

double max_wheel_torque_nm_for(const AgentSpec& agent) {
  const ctrl::AgentConfig& c = agent.config;
  const double force_n = c.body.mass_kg * ctrl::linear_accel_bound_mps2(c.limits, c.body);
  const double torque_nm = c.body.inertia_kgm2 * ctrl::turn_accel_bound_radps2(c.limits, c.body);
  // The worst direction: a mecanum wheel carries |Fx| + |Fy|, largest at 45°.
  const drive::BodyWrench worst = is_unicycle(agent) ? drive::BodyWrench{force_n, 0.0, torque_nm}
                                                     : drive::BodyWrench{force_n / std::sqrt(2.0),
                                                                         force_n / std::sqrt(2.0), torque_nm};
  drive::WheelValues wheels_nm{};
  if (!is_ok(drive::wheel_torques_from_body_wrench(base_geometry_for(c.dynamics), worst, wheels_nm))) return 0.0;
  double largest_nm = 0.0;
  for (const double t : wheels_nm) largest_nm = std::max(largest_nm, std::fabs(t));
  return kWheelTorqueMargin * largest_nm;
}

std::string agent_file_text(const Scenario& scenario, const AgentSpec& agent, const AgentFileOptions& options) {
  const ctrl::AgentConfig& c = agent.config;
  const bool unicycle = is_unicycle(agent);
  std::ostringstream o;
  o.precision(17);
  o << "# Written by dfsim from " << scenario.source_path << " (docs/processes.md)\n";
  o << "agent_id = " << c.id << "\n\n";
  o << "[loop]\nclock = \"" << (options.realtime ? "monotonic" : "lockstep") << "\"\nperiod_s = " << scenario.period_s
    << "\ntime_base = \"simulator\"\nrun_id = " << options.run_id << "\n\n";
  o << "[dds]\ndomain_id = " << options.domain_id << "\n\n";
  o << "[can]\ninterface = \"" << options.can_interface << "\"\n";
  o << "base = \"" << (unicycle ? "differential" : "mecanum") << "\"\n";
  o << "nodes = " << (unicycle ? "[1, 2]" : "[1, 2, 3, 4]") << "\n";
  o << "wheel_radius_m = " << kWheelRadius_m << "\ntrack_width_m = " << kTrackWidth_m
    << "\nhalf_wheelbase_m = " << kHalfWheelbase_m << "\nhalf_track_m = " << kHalfTrack_m << "\n";
  o << "max_wheel_revps = " << max_wheel_revps_for(agent) << "\nheartbeat_timeout_s = 0.35\n";
  const bool second_order = ctrl::is_second_order(c.dynamics);
  if (second_order) o << "control_mode = \"torque\"\nmax_wheel_torque_nm = " << max_wheel_torque_nm_for(agent) << "\n";
  o << "\n[robot]\ndynamics = \"" << agent::kDynamicsNames[static_cast<std::size_t>(c.dynamics)] << "\"\n";
  o << "steering = \"" << steering_name(c.steering) << "\"\nlook_ahead_m = " << c.look_ahead_m << "\n";
  o << "max_speed_mps = " << c.limits.max_speed_mps << "\nmax_turn_radps = " << c.limits.max_turn_radps << "\n";
  o << "collision_radius_m = " << c.radii.safety_m << "\ncomms_radius_m = " << c.radii.detection_m << "\n";
  o << "guard_share = " << c.guard_share << "\n";
  o << "start_x_m = " << agent.start.x_m << "\nstart_y_m = " << agent.start.y_m
    << "\nstart_theta_rad = " << agent.start.theta_rad << "\n";
  write_drift(o, c, second_order);
  o << "\n";
  const ctrl::AdfParams& a = c.adf;
  o << "[adf]\nkind = \"" << adf_kind_name(a.kind) << "\"\namplitude = " << a.amplitude << "\nsigma_x_m = " << a.sigma_x_m
    << "\nsigma_y_m = " << a.sigma_y_m << "\nfov_slope_per_m = " << a.fov_slope_per_m << "\nfov_angle_rad = "
    << a.fov_angle_rad << "\nradius_m = " << a.radius_m << "\nwindow_sigmas = " << a.window_sigmas << "\n\n";
  const ctrl::SwitchingParams& s = c.switching;
  o << "[switching]\nstall_gradient = " << s.stall_gradient << "\nrecover_gradient = " << s.recover_gradient
    << "\nreach_m = " << s.reach_m << "\nuncovered_share = " << s.uncovered_share << "\nclaim_exclusion_m = "
    << s.claim_exclusion_m << "\nclaim_timeout_s = " << s.claim_timeout_s << "\nidle_recheck_s = " << s.idle_recheck_s
    << "\n\n";
  o << "[comms]\nrange_m = " << scenario.comms.range_m << "\nneighbour_timeout_s = " << options.neighbour_timeout_s
    << "\ntiles_per_tick = " << scenario.comms.tiles_per_tick << "\nwait_for_neighbours = " << others_to_wait_for(scenario) << "\n\n";
  write_connectivity(o, c.connectivity);
  o << "\n";
  write_obstacles(o, c.obstacles);
  return o.str();
}

std::string agent_file_path(const std::string& out_dir, std::uint16_t agent_id) {
  return out_dir + "/agents/agent_" + std::to_string(agent_id) + ".toml";
}

}  // namespace dfcov::sim
