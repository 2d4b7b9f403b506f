#pragma once
// dfcov_msg_ProximityScan (idl/dfcov.idl) ↔ ctrl::ProximityScan, and the checks a received scan
// passes before it reaches the obstacle memory (docs/agent.md, "Rejection rules").
//
// On the wire a beam without a return has range +inf, and the scan carries no pose: the agent
// places the sweep at its own pose of the scan's time, the pose it steers by (docs/dds.md).
#include <cstdint>
#include <limits>

#include "dfcov.h"
#include "dfcov/agent/input_verdict.hpp"
#include "dfcov/common/status.hpp"
#include "dfcov/controller/sense/proximity_scan.hpp"

namespace dfcov::agent {

// The simulator's side. Ranges and bearings narrow to float; rounding keeps a return within
// [0, max_range_m] there too. The sensor pose stays behind.
void to_msg(const ctrl::ProximityScan& scan, dfcov_msg_ProximityScan& out);
// The agent's side: the sweep as seen from `sensor_pose`. Only meaningful for a scan that
// scan_verdict() accepted.
void from_msg(const dfcov_msg_ProximityScan& m, const Pose& sensor_pose, ctrl::ProximityScan& out);

// What a scan is judged against: whose it must be, the last one taken, and the tick whose pose
// will place it, with how far from that tick a stamp may be before the pose no longer fits.
struct ScanWindow {
  std::uint16_t own_id = 0;
  double last_scan_s = -std::numeric_limits<double>::infinity();
  double now_s = 0.0;
  double max_age_s = 0.0;    // stamped before now_s − this: too_old
  double max_ahead_s = 0.0;  // stamped after now_s + this: future
};

// not_ours (another agent's id), bad_params (count beyond the array, max range ≤ 0, a finite
// range outside [0, max range]), not_finite (time, max range, a used bearing; a used range that
// is NaN or −inf: only +inf means something), stale (not after the last scan taken),
// future / too_old (outside the window), else accepted.
Verdict scan_verdict(const dfcov_msg_ProximityScan& m, const ScanWindow& window);

// The verdict of the controller's answer to receive_scan().
Verdict scan_verdict(Status received);

}  // namespace dfcov::agent
