#include "dfcov/agent/scan_conversions.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::agent {

static_assert(ctrl::kMaxScanBeams == dfcov_msg_kMaxProximityRays, "the wire scan mirrors the controller's");

namespace {

constexpr float kNoReturn = std::numeric_limits<float>::infinity();

bool used_numbers_finite(const dfcov_msg_ProximityScan& m) {
  if (!std::isfinite(m.time_s) || !std::isfinite(m.max_range_m)) return false;
  for (std::size_t k = 0; k < m.count; ++k) {
    if (!std::isfinite(m.bearings_rad[k])) return false;
    const float range = m.ranges_m[k];
    if (std::isnan(range) || range == -kNoReturn) return false;
  }
  return true;
}

bool ranges_within(const dfcov_msg_ProximityScan& m) {
  for (std::size_t k = 0; k < m.count; ++k) {
    const float range = m.ranges_m[k];
    if (range != kNoReturn && (range < 0.0f || range > m.max_range_m)) return false;
  }
  return true;
}

}  // namespace

void to_msg(const ctrl::ProximityScan& scan, dfcov_msg_ProximityScan& out) {
  out.agent_id = scan.agent_id;
  out.time_s = scan.time_s;
  out.max_range_m = static_cast<float>(scan.max_range_m);
  out.count = static_cast<std::uint8_t>(std::min<std::size_t>(scan.count, dfcov_msg_kMaxProximityRays));
  for (std::size_t k = 0; k < dfcov_msg_kMaxProximityRays; ++k) {
    const bool used = k < out.count;
    const ctrl::ScanBeam& beam = scan.beams[k];
    out.bearings_rad[k] = used ? static_cast<float>(beam.bearing_rad) : 0.0f;
    out.ranges_m[k] = used && beam.returned ? static_cast<float>(beam.range_m) : kNoReturn;
  }
}

void from_msg(const dfcov_msg_ProximityScan& m, const Pose& sensor_pose, ctrl::ProximityScan& out) {
  out.agent_id = m.agent_id;
  out.time_s = m.time_s;
  out.sensor_pose = sensor_pose;
  out.max_range_m = static_cast<double>(m.max_range_m);
  out.count = static_cast<std::uint8_t>(std::min<std::size_t>(m.count, ctrl::kMaxScanBeams));
  for (std::size_t k = 0; k < out.beams.size(); ++k) {
    ctrl::ScanBeam& beam = out.beams[k];
    const bool used = k < out.count;
    beam.bearing_rad = used ? static_cast<double>(m.bearings_rad[k]) : 0.0;
    beam.returned = used && m.ranges_m[k] != kNoReturn;
    beam.range_m = beam.returned ? static_cast<double>(m.ranges_m[k]) : 0.0;
  }
}

Verdict scan_verdict(const dfcov_msg_ProximityScan& m, const ScanWindow& w) {
  if (m.agent_id != w.own_id) return Verdict::not_ours;
  if (m.count > dfcov_msg_kMaxProximityRays) return Verdict::bad_params;
  if (!used_numbers_finite(m)) return Verdict::not_finite;
  if (!(m.max_range_m > 0.0f) || !ranges_within(m)) return Verdict::bad_params;
  if (m.time_s <= w.last_scan_s) return Verdict::stale;
  if (m.time_s > w.now_s + w.max_ahead_s) return Verdict::future;
  if (m.time_s < w.now_s - w.max_age_s) return Verdict::too_old;
  return Verdict::accepted;
}

Verdict scan_verdict(Status received) {
  switch (received) {
    case Status::ok: return Verdict::accepted;
    case Status::not_finite: return Verdict::not_finite;
    case Status::unknown_id: return Verdict::not_ours;
    default: return Verdict::bad_params;
  }
}

}  // namespace dfcov::agent
