#pragma once
// The simulator's side of an agent's proximity sensor (thesis Ch. 3): the world is known here,
// the agent gets only what its beams return. n beams fanned over a field of view in the body
// frame, each reporting the first obstacle surface within the maximum range (plus Gaussian
// range noise) or free space, swept at a fixed rate. The sensor sees obstacles only: other
// robots reach an agent as neighbours.
#include <cstdint>

#include "dfcov/controller/sense/proximity_scan.hpp"
#include "world/obstacle_world.hpp"

namespace dfcov::sim {

struct SensorSpec {
  std::int32_t beams = 16;     // 1 … ctrl::kMaxScanBeams
  double fov_deg = 360.0;      // (0, 360]
  double range_m = 5.0;        // > 0
  double rate_hz = 10.0;       // > 0, at most one scan per control period
  double noise_m = 0.01;       // standard deviation of the range noise, ≥ 0
  std::uint64_t seed = 1;      // with the agent id, seeds the noise: a run repeats exactly
};

class ProximitySensor {
 public:
  // `world` must outlive the sensor.
  ProximitySensor(const SensorSpec& spec, std::uint16_t agent_id, const ObstacleWorld& world);

  // Scans are due at t = k / rate_hz (k = 0, 1, ...); in a stepped simulation a scan is taken
  // at the first step at or after its time, and a late step does not shift the ones after.
  bool scan_due(double t_s) const;
  // Sweeps from `pose` at t_s and counts the scan as taken; the caller hands the result to
  // the agent's controller.
  ctrl::ProximityScan scan(const Pose& pose, double t_s);

  // Beam k's bearing in the body frame: a full circle starts straight ahead and goes round
  // counter-clockwise; a narrower view spreads the beams evenly from −fov/2 to +fov/2.
  double bearing_rad(std::int32_t k) const;
  const SensorSpec& spec() const { return spec_; }

 private:
  double gaussian();

  SensorSpec spec_;
  std::uint16_t agent_id_;
  const ObstacleWorld* world_;
  std::int64_t next_scan_ = 0;     // index k of the next scan, due at k / rate
  std::uint64_t noise_state_ = 0;  // splitmix64: fully specified, so identical everywhere
};

}  // namespace dfcov::sim
