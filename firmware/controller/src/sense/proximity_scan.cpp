#include "dfcov/controller/sense/proximity_scan.hpp"

#include <cmath>

namespace dfcov::ctrl {

Status validate(const ProximityScan& scan) {
  if (!std::isfinite(scan.time_s) || !is_finite(scan.sensor_pose) || !std::isfinite(scan.max_range_m)) {
    return Status::not_finite;
  }
  if (scan.count > kMaxScanBeams) return Status::capacity_exceeded;
  if (!(scan.max_range_m > 0.0)) return Status::invalid_argument;
  for (std::size_t k = 0; k < scan.count; ++k) {
    const ScanBeam& beam = scan.beams[k];
    if (!std::isfinite(beam.bearing_rad)) return Status::not_finite;
    if (!beam.returned) continue;
    if (!std::isfinite(beam.range_m)) return Status::not_finite;
    if (beam.range_m < 0.0 || beam.range_m > scan.max_range_m) return Status::invalid_argument;
  }
  return Status::ok;
}

Vec2 beam_point(const ProximityScan& scan, std::size_t k, double range_m) {
  const double angle = scan.sensor_pose.theta_rad + scan.beams[k].bearing_rad;
  return scan.sensor_pose.position() + range_m * Vec2(std::cos(angle), std::sin(angle));
}

}  // namespace dfcov::ctrl
