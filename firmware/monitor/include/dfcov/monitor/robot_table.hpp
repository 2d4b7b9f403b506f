#pragma once
// dfmonitor's table: one row per robot heard on the domain, sorted by agent id, with its latest
// pose (and the speed from the two latest), its latest status and when it was last heard on the
// monitor's own clock. Rows stay once heard: a robot that falls silent is exactly what the
// operator must still see (silence.hpp).
//
// Bounded: a domain with more robots than the capacity shows the first ones heard and counts
// the samples of the others, rather than growing without limit on a domain full of strangers.
// A sample that is not fit to show (a non-finite number, a drive count beyond its array) is
// counted against its robot and not applied, so one bad sample never replaces a good line; it
// still proves the robot is talking.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "dfcov/monitor/samples.hpp"

namespace dfcov::monitor {

struct RobotRow {
  std::uint16_t agent_id = 0;
  double last_heard_s = 0.0;  // monitor clock: any sample, good or bad
  bool has_pose = false;
  PoseSample pose{};
  double speed_mps = std::numeric_limits<double>::quiet_NaN();  // NaN until two poses
  bool has_status = false;
  StatusSample status{};
  std::uint32_t bad_samples = 0;
};

class RobotTable {
 public:
  static constexpr std::size_t kDefaultCapacity = 128;
  explicit RobotTable(std::size_t capacity = kDefaultCapacity);

  // now_s: the monitor's clock when the sample was taken.
  void on_pose(const PoseSample& sample, double now_s);
  void on_status(const StatusSample& sample, double now_s);

  const std::vector<RobotRow>& rows() const { return rows_; }
  std::size_t capacity() const { return capacity_; }
  // Samples of robots that found the table full.
  std::uint64_t overflow_samples() const { return overflow_samples_; }

 private:
  // The robot's row, added in id order if there is room; nullptr when the table is full.
  RobotRow* row_for(std::uint16_t agent_id, double now_s);

  std::size_t capacity_;
  std::vector<RobotRow> rows_;
  std::uint64_t overflow_samples_ = 0;
};

// Fit to show: every double finite and the drive count within its array.
bool is_valid(const PoseSample& sample);
bool is_valid(const StatusSample& sample);

}  // namespace dfcov::monitor
