#pragma once
// One sweep of an agent's proximity sensor (thesis Ch. 3): n beams fanned out in the body
// frame, each either a return at some range or free space up to the sensor's maximum range.
//
// The layout mirrors the DDS type dfcov::msg::ProximityScan (idl/dfcov.idl) so that process
// mode can carry it: agent_id, time_s, count, and per beam a bearing and a range in the body
// frame (same capacity, kMaxProximityRays = kMaxScanBeams = 32). It adds what the wire type
// leaves implicit and the memory needs: the world pose the sensor had when it swept
// (process mode: the agent's own pose at time_s), the maximum range, and an explicit
// no-return flag (on the wire: a range of +inf).
#include <array>
#include <cstdint>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/controller/capacity.hpp"

namespace dfcov::ctrl {

struct ScanBeam {
  double bearing_rad = 0.0;  // from the heading, counter-clockwise (body frame)
  double range_m = 0.0;      // to the return, in [0, max_range_m]; unused without a return
  bool returned = false;     // false: nothing within max_range_m along this beam
};

struct ProximityScan {
  std::uint16_t agent_id = 0;
  double time_s = 0.0;
  // The sensor sits at the body's centre, facing along the heading.
  Pose sensor_pose{};
  double max_range_m = 0.0;
  std::uint8_t count = 0;  // beams used, ≤ kMaxScanBeams
  std::array<ScanBeam, kMaxScanBeams> beams{};
};

// ok, or not_finite (time, pose, range or a used beam's numbers), capacity_exceeded (count),
// invalid_argument (max range ≤ 0, a returned range outside [0, max range]).
Status validate(const ProximityScan& scan);

// Where beam k's return lies in the world (meaningful only when it returned).
Vec2 beam_point(const ProximityScan& scan, std::size_t k, double range_m);

}  // namespace dfcov::ctrl
