#include "world/proximity_sensor.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::sim {

namespace {

// Scan times k / rate are compared with step times k' · period, both rounded: a scan due at
// the same instant as a step must count as due at that step.
constexpr double kTimeSlack_s = 1e-9;

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

ProximitySensor::ProximitySensor(const SensorSpec& spec, std::uint16_t agent_id, const ObstacleWorld& world)
    : spec_(spec), agent_id_(agent_id), world_(&world) {
  // Each agent its own stream: the seed and the id mixed, not added, so that (seed, id) and
  // (seed + 1, id − 1) differ.
  std::uint64_t mix = spec.seed;
  noise_state_ = splitmix64(mix) ^ (static_cast<std::uint64_t>(agent_id) * 0xD6E8FEB86659FD93ull);
}

bool ProximitySensor::scan_due(double t_s) const {
  return t_s + kTimeSlack_s >= static_cast<double>(next_scan_) / spec_.rate_hz;
}

double ProximitySensor::bearing_rad(std::int32_t k) const {
  const double fov_rad = spec_.fov_deg * kPi / 180.0;
  if (spec_.fov_deg >= 360.0) {
    const double bearing = 2.0 * kPi * k / spec_.beams;
    return bearing > kPi ? bearing - 2.0 * kPi : bearing;  // (−π, π], with straight back at +π
  }
  if (spec_.beams == 1) return 0.0;
  return -0.5 * fov_rad + fov_rad * k / (spec_.beams - 1);
}

// Box–Muller on 53-bit uniforms from splitmix64: the standard library's normal distribution
// differs between implementations, and a run must repeat on every machine.
double ProximitySensor::gaussian() {
  const double u1 = 1.0 - static_cast<double>(splitmix64(noise_state_) >> 11) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(splitmix64(noise_state_) >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

ctrl::ProximityScan ProximitySensor::scan(const Pose& pose, double t_s) {
  ctrl::ProximityScan s;
  s.agent_id = agent_id_;
  s.time_s = t_s;
  s.sensor_pose = pose;
  s.max_range_m = spec_.range_m;
  s.count = static_cast<std::uint8_t>(std::min<std::int32_t>(spec_.beams, ctrl::kMaxScanBeams));
  for (std::int32_t k = 0; k < s.count; ++k) {
    ctrl::ScanBeam& beam = s.beams[static_cast<std::size_t>(k)];
    beam.bearing_rad = bearing_rad(k);
    const std::optional<double> hit =
        world_->ray_m(pose.position(), pose.theta_rad + beam.bearing_rad, spec_.range_m, t_s);
    beam.returned = hit.has_value();
    // Noise may not turn a return into free space (or move it behind the sensor): clamped.
    beam.range_m = hit ? std::clamp(*hit + spec_.noise_m * gaussian(), 0.0, spec_.range_m) : 0.0;
  }
  next_scan_ = static_cast<std::int64_t>(std::floor(t_s * spec_.rate_hz + kTimeSlack_s)) + 1;
  return s;
}

}  // namespace dfcov::sim
