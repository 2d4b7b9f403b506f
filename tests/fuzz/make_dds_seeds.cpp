// Writes the seed corpus of fuzz_dds_samples: byte strings of the form it reads (an operation
// byte, then the sample's bytes), made of well-formed samples a real team sends, so the fuzzer
// starts from inputs that pass the gates and reach the controller. Usage: make_dds_seeds DIR
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dfcov/agent/conversions.hpp"

namespace {

using namespace dfcov;

class Seed {
 public:
  template <typename T>
  Seed& op(std::uint8_t code, const T& sample) {
    bytes_.push_back(code);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&sample);
    bytes_.insert(bytes_.end(), p, p + sizeof sample);
    return *this;
  }
  Seed& tick(std::uint8_t periods) {
    bytes_.push_back(8);
    bytes_.push_back(periods);
    return *this;
  }
  bool write(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return false;
    const bool ok = std::fwrite(bytes_.data(), 1, bytes_.size(), f) == bytes_.size();
    return std::fclose(f) == 0 && ok;
  }
  Seed& range(bool limited) {
    bytes_.insert(bytes_.begin(), static_cast<std::uint8_t>(limited ? 1 : 0));
    return *this;
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

ctrl::AgentConfig neighbour_config(std::uint16_t id) {
  ctrl::AgentConfig c;
  c.id = id;
  c.adf.kind = ctrl::AdfKind::gaussian;
  c.adf.amplitude = 3.0;
  c.adf.sigma_x_m = c.adf.sigma_y_m = 2.0;
  c.limits = ctrl::Limits{1.0, 1.0};
  c.radii = ctrl::CollisionRadii{0.5, 1.0};
  return c;
}

dfcov_msg_AgentPose pose(std::uint16_t id, double t_s, double x_m, double y_m) {
  dfcov_msg_AgentPose m{};
  m.agent_id = id;
  m.time_s = t_s;
  m.x_m = x_m;
  m.y_m = y_m;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_dds_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];

  // Two neighbours that speak, move and cover; ticks between.
  Seed team;
  team.op(0, agent::descriptor_msg(neighbour_config(2))).op(0, agent::descriptor_msg(neighbour_config(3)));
  for (int k = 0; k < 4; ++k) {
    const double t_s = 1.0 + 0.05 * (k + 1);
    team.tick(1).op(1, pose(2, t_s, 14.0 + 0.1 * k, 12.0)).op(1, pose(3, t_s, 10.0, 13.0 - 0.1 * k));
    dfcov_msg_CoverageSample s{};
    s.source_id = 2;
    s.time_s = t_s;
    s.hold_s = 0.05;
    s.x_m = 14.0;
    s.y_m = 12.0;
    s.adf = agent::to_msg(neighbour_config(2).adf);
    team.op(2, s);
  }
  dfcov_msg_WaypointClaim claim{};
  claim.source_id = 3;
  claim.time_s = 1.2;
  claim.x_m = 20.0;
  claim.y_m = 20.0;
  claim.active = true;
  team.op(4, claim).tick(1);
  bool ok = team.write(dir + "/team");

  // A valid effective-coverage mission, then a tick.
  dfcov_msg_Mission mission{};
  mission.mission_id = 2;
  mission.task_kind = 3;
  mission.required_coverage = 5.0;
  mission.penalty_exponent = 3;
  mission.gain_coverage = 1.0;
  mission.gain_collision = 1.0;
  mission.gain_waypoint = 1.0;
  mission.cell_m = 1.0;
  mission.cols = 30;
  mission.rows = 30;
  Seed retask;
  retask.op(5, mission).op(0, agent::descriptor_msg(neighbour_config(4))).tick(1).op(1, pose(4, 1.05, 12.5, 12.0)).tick(2);
  ok = retask.write(dir + "/retask") && ok;

  // A scan and a connectivity state of our own id, with a range limit.
  dfcov_msg_ProximityScan scan{};
  scan.agent_id = 1;
  scan.time_s = 1.0;
  scan.max_range_m = 4.0;
  dfcov_msg_ConnectivityState state{};
  state.source_id = 2;
  state.time_s = 1.0;
  Seed sensors;
  sensors.op(6, scan).op(7, state).tick(1).range(true);
  ok = sensors.write(dir + "/sensors") && ok;

  if (!ok) std::fprintf(stderr, "cannot write into %s\n", dir.c_str());
  return ok ? 0 : 1;
}
