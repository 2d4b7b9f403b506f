#include "processes/agent_file.hpp"

#include <cmath>
#include <ostream>
#include <sstream>

#include "dfcov/agent/obstacle_fields.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"

namespace dfcov::sim {

namespace {

constexpr double kWheelRadius_m = 0.05;
constexpr double kTrackWidth_m = 0.30;
constexpr double kHalfWheelbase_m = 0.15;
constexpr double kHalfTrack_m = 0.15;
constexpr double kWheelSpeedMargin = 1.5;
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

bool is_unicycle(const AgentSpec& agent) { return agent.config.dynamics == ctrl::DynamicsKind::unicycle; }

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

}  // namespace

drive::BaseGeometry base_geometry_for(ctrl::DynamicsKind dynamics) {
  drive::BaseGeometry g;
  g.kind = dynamics == ctrl::DynamicsKind::unicycle ? drive::BaseKind::differential : drive::BaseKind::mecanum;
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

std::string agent_file_text(const Scenario& scenario, const AgentSpec& agent, const AgentFileOptions& options) {
  const ctrl::AgentConfig& c = agent.config;
  const bool unicycle = is_unicycle(agent);
  std::ostringstream o;
  o.precision(17);
  o << "# Written by dfsim from " << scenario.source_path << " (docs/processes.md)\n";
  o << "agent_id = " << c.id << "\n\n";
  o << "[loop]\nclock = \"" << (options.realtime ? "monotonic" : "lockstep") << "\"\nperiod_s = " << scenario.period_s
    << "\n\n";
  o << "[dds]\ndomain_id = " << options.domain_id << "\n\n";
  o << "[can]\ninterface = \"" << options.can_interface << "\"\n";
  o << "base = \"" << (unicycle ? "differential" : "mecanum") << "\"\n";
  o << "nodes = " << (unicycle ? "[1, 2]" : "[1, 2, 3, 4]") << "\n";
  o << "wheel_radius_m = " << kWheelRadius_m << "\ntrack_width_m = " << kTrackWidth_m
    << "\nhalf_wheelbase_m = " << kHalfWheelbase_m << "\nhalf_track_m = " << kHalfTrack_m << "\n";
  o << "max_wheel_revps = " << max_wheel_revps_for(agent) << "\nheartbeat_timeout_s = 0.35\n\n";
  o << "[robot]\ndynamics = \"" << (unicycle ? "unicycle" : "single_integrator") << "\"\n";
  o << "steering = \"" << steering_name(c.steering) << "\"\nlook_ahead_m = " << c.look_ahead_m << "\n";
  o << "max_speed_mps = " << c.limits.max_speed_mps << "\nmax_turn_radps = " << c.limits.max_turn_radps << "\n";
  o << "collision_radius_m = " << c.radii.safety_m << "\ncomms_radius_m = " << c.radii.detection_m << "\n";
  o << "guard_share = " << c.guard_share << "\n";
  o << "start_x_m = " << agent.start.x_m << "\nstart_y_m = " << agent.start.y_m
    << "\nstart_theta_rad = " << agent.start.theta_rad << "\n\n";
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
    << "\ntiles_per_tick = " << scenario.comms.tiles_per_tick << "\n\n";
  write_connectivity(o, c.connectivity);
  o << "\n";
  write_obstacles(o, c.obstacles);
  return o.str();
}

std::string agent_file_path(const std::string& out_dir, std::uint16_t agent_id) {
  return out_dir + "/agents/agent_" + std::to_string(agent_id) + ".toml";
}

}  // namespace dfcov::sim
