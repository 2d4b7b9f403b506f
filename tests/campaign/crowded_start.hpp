#pragma once
// One random, crowded start of the safety campaign (docs/safety-campaign.md) as a scenario file.
// A start is fixed by (campaign seed, index) alone, so any start of a recorded campaign can be
// written again from its two numbers and rerun with `dfsim run`.
//
// What is drawn: a team of 4–12 agents of a random mix of Gaussian single integrators,
// field-of-view unicycles and (in about half the starts) robots with mass (Gaussian double
// integrators, field-of-view dynamic unicycles); the task (effective coverage, a uniform
// deployment, or a target on the crowd); the crowd's place in the map; every body 2r–3r from
// another and no closer than 2r to any; random headings; every agent at the largest speed its
// controller accepts; the radio's delay, loss probability and seed. Every step is logged, so
// metrics.csv holds the closest pair at every step, not one in ten.
#include <cstdint>
#include <string>

namespace dfcov::campaign {

struct CrowdedStart {
  std::string name;        // scenario name, e.g. "safety-7-003"
  std::string toml;        // the scenario file
  int agents = 0;
  int single_integrators = 0;
  int unicycles = 0;
  int with_mass = 0;       // double integrators + dynamic unicycles
  std::string task;        // "effective", "uniform" or "targets"
  double delay_s = 0.0;
  double loss_probability = 0.0;
  double closest_start_m = 0.0;  // the smallest distance between two starts
};

// The figures every start shares.
inline constexpr double kSafetyM = 0.5;       // r
inline constexpr double kDetectionM = 1.0;    // R
inline constexpr double kPeriodS = 0.05;
inline constexpr double kDurationS = 30.0;

// Which robots a start may have. Process mode with ideal actuation refuses robots with mass
// (docs/processes.md), so its campaign draws first-order teams only.
enum class Team { mixed, first_order };

// The start `index` of the campaign `seed`. The same (seed, index) places the same crowd with
// the same radio for either team; a first-order team only never has robots with mass.
CrowdedStart crowded_start(std::uint64_t seed, int index, Team team = Team::mixed);

// Largest speeds the controller accepts (docs/scenario-format.md, "The speed rule" and "The
// stopping rule"), times 0.999 so that rounding in the file cannot push them over.
double first_order_top_speed_mps();
double with_mass_top_speed_mps(double accel_mps2);

}  // namespace dfcov::campaign
