#include "crowded_start.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace dfcov::campaign {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWorldM = 30.0;
constexpr double kGuardShare = 0.45;  // the scenario default, which these files keep
constexpr double kTurnRadps = 4.0;    // turn rates have no safety rule; fast, as test_discrete_safety

// splitmix64: one 64-bit state, the same numbers on every platform and compiler (the standard
// library's distributions are not), so a recorded (seed, index) always gives the same start.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return unit() < p; }

 private:
  std::uint64_t state_;
};

// splitmix64's finaliser: a bijection that scatters nearby inputs over all 64 bits.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

enum class Kind { single_integrator, unicycle, double_integrator, dynamic_unicycle };

struct Body {
  double x_m;
  double y_m;
  double theta_rad;
  Kind kind;
  double accel_mps2;  // robots with mass only
};

// Grows a crowd from its centre: each new body 2r–3r from a body already placed, no closer than
// 2r to any, inside the map with a margin. Returns fewer bodies only if the map is too small.
std::vector<Body> place_crowd(Draws& draws, int count, double centre_x_m, double centre_y_m) {
  std::vector<Body> bodies;
  bodies.push_back({centre_x_m, centre_y_m, 0.0, Kind::single_integrator, 0.0});
  const double lo_m = 2.0 * kSafetyM;
  const double hi_m = 3.0 * kSafetyM;
  const double margin_m = 0.5;
  for (int tries = 0; static_cast<int>(bodies.size()) < count && tries < 100000; ++tries) {
    const Body& anchor = bodies[static_cast<std::size_t>(draws.integer(0, static_cast<int>(bodies.size()) - 1))];
    const double angle = draws.uniform(-kPi, kPi);
    const double d = draws.uniform(lo_m, hi_m);
    const double x = anchor.x_m + d * std::cos(angle);
    const double y = anchor.y_m + d * std::sin(angle);
    if (x < margin_m || y < margin_m || x > kWorldM - margin_m || y > kWorldM - margin_m) continue;
    bool clear = true;
    for (const Body& b : bodies) clear = clear && std::hypot(b.x_m - x, b.y_m - y) >= lo_m;
    if (clear) bodies.push_back({x, y, 0.0, Kind::single_integrator, 0.0});
  }
  return bodies;
}

const char* dynamics_name(Kind k) {
  switch (k) {
    case Kind::single_integrator: return "single_integrator";
    case Kind::unicycle: return "unicycle";
    case Kind::double_integrator: return "double_integrator";
    case Kind::dynamic_unicycle: return "dynamic_unicycle";
  }
  return "?";
}

bool field_of_view(Kind k) { return k == Kind::unicycle || k == Kind::dynamic_unicycle; }
bool with_mass(Kind k) { return k == Kind::double_integrator || k == Kind::dynamic_unicycle; }

}  // namespace

double first_order_top_speed_mps() {
  const double r_guard_m = kSafetyM + 0.02 * (kDetectionM - kSafetyM);
  return 0.999 * kGuardShare * (kDetectionM - r_guard_m) / kPeriodS;
}

double with_mass_top_speed_mps(double accel_mps2) {
  // 3v²/2a + 2Tv = R − r_g, the positive root.
  const double r_guard_m = kSafetyM + 0.02 * (kDetectionM - kSafetyM);
  const double a = 1.5 / accel_mps2;
  const double b = 2.0 * kPeriodS;
  const double c = -(kDetectionM - r_guard_m);
  return 0.999 * (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
}

CrowdedStart crowded_start(std::uint64_t seed, int index, Team team) {
  // Each start its own stream, so start k does not depend on how many came before it. The
  // state is a hash of (seed, index): splitmix64 steps its state by a constant, so states set
  // that constant apart (index·constant) would be one stream shifted, and starts would repeat.
  Draws draws(mix64(mix64(seed) ^ (static_cast<std::uint64_t>(index) + 0x632BE59BD9B4E019ull)));
  CrowdedStart start;
  char name[64];
  std::snprintf(name, sizeof name, "safety-%llu-%03d", static_cast<unsigned long long>(seed), index);
  start.name = name;

  const int wanted = draws.integer(4, 12);
  const bool mass_allowed = draws.chance(0.5) && team == Team::mixed;
  const double centre_x_m = draws.uniform(3.0, kWorldM - 3.0);
  const double centre_y_m = draws.uniform(3.0, kWorldM - 3.0);
  std::vector<Body> bodies = place_crowd(draws, wanted, centre_x_m, centre_y_m);
  for (Body& b : bodies) {
    b.theta_rad = draws.uniform(-kPi, kPi);
    b.kind = static_cast<Kind>(draws.integer(0, mass_allowed ? 3 : 1));
    b.accel_mps2 = draws.uniform(1.0, 3.0);
  }
  const int task = draws.integer(0, 3);  // effective twice as often: waypoints and mode switches
  start.task = task <= 1 ? "effective" : task == 2 ? "uniform" : "targets";
  start.delay_s = draws.uniform(0.0, 0.25);
  start.loss_probability = draws.uniform(0.0, 0.3);
  const int comms_seed = draws.integer(1, 1000000);

  start.agents = static_cast<int>(bodies.size());
  start.closest_start_m = INFINITY;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      start.closest_start_m =
          std::fmin(start.closest_start_m, std::hypot(bodies[i].x_m - bodies[j].x_m, bodies[i].y_m - bodies[j].y_m));
    }
  }

  std::ostringstream t;
  t.precision(10);
  t << "name = \"" << start.name << "\"\n"
    << "description = \"Safety campaign start " << index << " of seed " << seed
    << " (tests/campaign/crowded_start.cpp): a crowded random start at full speed with radio delay and loss.\"\n\n"
    << "[world]\norigin_m = [0.0, 0.0]\nsize_m = [" << kWorldM << ", " << kWorldM << "]\ncell_m = 1.0\n\n"
    << "[time]\nduration_s = " << kDurationS << "\nperiod_s = " << kPeriodS << "\nlog_every_steps = 1\n\n"
    << "[task]\nkind = \"" << start.task << "\"\n";
  if (start.task == "effective") t << "required_coverage = 1.0\n";
  if (start.task == "targets") {
    t << "\n[[task.targets]]\nposition_m = [" << centre_x_m << ", " << centre_y_m
      << "]\nadf = { kind = \"gaussian\", amplitude = 5.0, sigma_m = 2.0 }\n";
  }
  t << "\n[collision]\nsafety_m = " << kSafetyM << "\ndetection_m = " << kDetectionM << "\n\n"
    << "[defaults]\ngains = { coverage = 1.0, collision = 1.0 }\n\n"
    << "[comms]\ndelay_s = " << start.delay_s << "\nloss_probability = " << start.loss_probability
    << "\nseed = " << comms_seed << "\n\n"
    << "[output]\ntask_map_times_s = []\n";
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    t << "\n[[agents]]\nid = " << i + 1 << "\ndynamics = \"" << dynamics_name(b.kind) << "\"\nstart = [" << b.x_m
      << ", " << b.y_m << ", " << b.theta_rad << "]\n";
    if (field_of_view(b.kind)) {
      t << "adf = { kind = \"field_of_view\", amplitude = 3.0, sigma_m = 3.0, slope_per_m = 2.0, angle_deg = 90.0 }\n";
    } else {
      t << "adf = { kind = \"gaussian\", amplitude = 3.0, sigma_m = 3.0 }\n";
    }
    if (with_mass(b.kind)) {
      t << "limits = { max_speed_mps = " << with_mass_top_speed_mps(b.accel_mps2) << ", max_turn_radps = " << kTurnRadps
        << ", max_accel_mps2 = " << b.accel_mps2 << ", max_turn_accel_radps2 = 4.0 }\n";
      ++start.with_mass;
    } else {
      t << "limits = { max_speed_mps = " << first_order_top_speed_mps() << ", max_turn_radps = " << kTurnRadps << " }\n";
      if (b.kind == Kind::single_integrator) ++start.single_integrators;
      if (b.kind == Kind::unicycle) ++start.unicycles;
    }
  }
  start.toml = t.str();
  return start;
}

}  // namespace dfcov::campaign
