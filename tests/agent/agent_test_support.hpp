#pragma once
// Shared by the agent's DDS tests: the agent file they run with and the Missions they send.
#include <cstdint>
#include <string>

#include "dfcov.h"

namespace dfcov::test {

// A lockstep agent with ideal actuation (no CAN) on `domain_id`, starting at (x, y).
inline std::string agent_file_text(std::uint16_t agent_id, std::uint32_t domain_id, double start_x_m,
                                   double start_y_m) {
  return "agent_id = " + std::to_string(agent_id) +
         "\n[loop]\nclock = \"lockstep\"\nperiod_s = 0.05\n"
         "[dds]\ndomain_id = " + std::to_string(domain_id) +
         "\n[can]\ninterface = \"\"\nbase = \"differential\"\nnodes = [1, 2]\n"
         "[robot]\ndynamics = \"unicycle\"\nsteering = \"automatic\"\nmax_speed_mps = 1.0\n"
         "max_turn_radps = 1.0\ncollision_radius_m = 0.5\ncomms_radius_m = 2.0\n"
         "start_x_m = " + std::to_string(start_x_m) + "\nstart_y_m = " + std::to_string(start_y_m) +
         "\nstart_theta_rad = 0.0\n"
         "[adf]\nkind = \"gaussian\"\nsigma_x_m = 1.0\nsigma_y_m = 1.0\n"
         "[comms]\nrange_m = 0.0\nneighbour_timeout_s = 1.0\ntiles_per_tick = 1\n";
}

// Uniform deployment on a 10 m × 10 m grid of 0.5 m cells (kind 0), or effective coverage (3).
inline dfcov_msg_Mission mission_msg(std::uint32_t mission_id, std::uint8_t task_kind) {
  dfcov_msg_Mission m{};
  m.mission_id = mission_id;
  m.task_kind = task_kind;
  m.uniform_level = 1.0;
  m.density_source = 0;
  m.sinusoid_amplitude = 0.5;
  m.sinusoid_wavenumber_per_m = 0.3;
  m.sinusoid_offset = 1.0;
  m.required_coverage = 1.0;
  m.decay_rate_per_s = 0.0;
  m.error_kind = 0;
  m.relative_offset = 1.0;
  m.penalty_exponent = 2;
  m.gain_coverage = 1.0;
  m.gain_collision = 1.0;
  m.gain_waypoint = 1.0;
  m.origin_x_m = 0.0;
  m.origin_y_m = 0.0;
  m.cell_m = 0.5;
  m.cols = 20;
  m.rows = 20;
  return m;
}

inline dfcov_msg_AgentDescriptor peer_descriptor(std::uint16_t id) {
  dfcov_msg_AgentDescriptor d{};
  d.agent_id = id;
  d.adf.kind = 0;
  d.adf.amplitude = 1.0;
  d.adf.sigma_x_m = 1.0;
  d.adf.sigma_y_m = 1.0;
  d.adf.fov_slope_per_m = 2.0;
  d.adf.fov_angle_rad = 1.5707963267948966;
  d.adf.radius_m = 1.0;
  d.adf.window_sigmas = 4.0;
  d.dynamics = 1;
  d.max_speed_mps = 1.0;
  d.max_turn_radps = 1.0;
  d.collision_radius_m = 0.5;
  d.comms_radius_m = 2.0;
  return d;
}

}  // namespace dfcov::test
