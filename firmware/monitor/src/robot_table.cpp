#include "dfcov/monitor/robot_table.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/monitor/pose_speed.hpp"

namespace dfcov::monitor {

bool is_valid(const PoseSample& s) {
  return std::isfinite(s.time_s) && std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.theta_rad);
}

bool is_valid(const StatusSample& s) {
  return std::isfinite(s.time_s) && std::isfinite(s.local_error) && s.drive_count <= kMaxDrives;
}

RobotTable::RobotTable(std::size_t capacity) : capacity_(capacity) { rows_.reserve(capacity_); }

RobotRow* RobotTable::row_for(std::uint16_t agent_id, double now_s) {
  const auto at = std::lower_bound(rows_.begin(), rows_.end(), agent_id,
                                   [](const RobotRow& row, std::uint16_t id) { return row.agent_id < id; });
  if (at != rows_.end() && at->agent_id == agent_id) {
    at->last_heard_s = now_s;
    return &*at;
  }
  if (rows_.size() >= capacity_) {
    ++overflow_samples_;
    return nullptr;
  }
  RobotRow row;
  row.agent_id = agent_id;
  row.last_heard_s = now_s;
  return &*rows_.insert(at, row);
}

void RobotTable::on_pose(const PoseSample& sample, double now_s) {
  RobotRow* row = row_for(sample.agent_id, now_s);
  if (row == nullptr) return;
  if (!is_valid(sample)) {
    ++row->bad_samples;
    return;
  }
  // Arrival order, not stamp order, decides the latest: an agent restarted with its clock at
  // zero must not be stuck behind its old stamps. Its first speed after that is unknown.
  row->speed_mps = row->has_pose ? speed_mps(row->pose, sample) : row->speed_mps;
  row->pose = sample;
  row->has_pose = true;
}

void RobotTable::on_status(const StatusSample& sample, double now_s) {
  RobotRow* row = row_for(sample.agent_id, now_s);
  if (row == nullptr) return;
  if (!is_valid(sample)) {
    ++row->bad_samples;
    return;
  }
  row->status = sample;
  row->has_status = true;
}

}  // namespace dfcov::monitor
