#include "dfcov/controller/sense/obstacle_memory.hpp"

#include <cmath>

namespace dfcov::ctrl {

namespace {

Vec2 beam_direction(const ProximityScan& scan, std::size_t k) {
  const double angle = scan.sensor_pose.theta_rad + scan.beams[k].bearing_rad;
  return Vec2(std::cos(angle), std::sin(angle));
}

// The map cell holding q, or false outside the map.
bool cell_of(const GridSpec& grid, const Vec2& q, std::size_t& cell) {
  if (!grid.contains(q)) return false;
  const double col = std::floor((q.x() - grid.origin_x_m) / grid.cell_m);
  const double row = std::floor((q.y() - grid.origin_y_m) / grid.cell_m);
  // contains() is tested in metres; rounding at the far edge could still give cols or rows.
  if (col < 0.0 || row < 0.0 || col >= grid.cols || row >= grid.rows) return false;
  cell = grid.index(static_cast<std::int32_t>(col), static_cast<std::int32_t>(row));
  return true;
}

}  // namespace

Status validate(const ObstacleMemoryParams& params) {
  if (!std::isfinite(params.resolution_m) || !std::isfinite(params.erase_width_m) ||
      !std::isfinite(params.timeout_s) || !std::isfinite(params.static_after_s)) {
    return Status::not_finite;
  }
  if (!(params.resolution_m > 0.0) || params.erase_width_m < 0.0 ||
      params.erase_width_m > 0.5 * params.resolution_m || !(params.timeout_s > 0.0) ||
      params.static_after_s < 0.0) {
    return Status::invalid_argument;
  }
  return Status::ok;
}

Status ObstacleMemory::configure(const ObstacleMemoryParams& params, const GridSpec& grid) {
  configured_ = false;
  if (const Status s = validate(params); !is_ok(s)) return s;
  if (const Status s = grid.validate(kMaxMapCells); !is_ok(s)) return s;
  params_ = params;
  grid_ = grid;
  has_scan_ = false;
  last_scan_s_ = 0.0;
  points_.clear();
  newly_occupied_.clear();
  occupied_.fill(0u);
  occupied_count_ = 0;
  configured_ = true;
  return Status::ok;
}

std::size_t ObstacleMemory::forget(double now_s) {
  std::size_t forgotten = 0;
  std::size_t i = 0;
  while (i < points_.size()) {
    if (now_s - points_[i].seen_s > params_.timeout_s) {
      points_.swap_remove(i);
      ++forgotten;
    } else {
      ++i;
    }
  }
  return forgotten;
}

bool ObstacleMemory::erased_by(const ProximityScan& scan, const Vec2& point) const {
  const Vec2 offset = point - scan.sensor_pose.position();
  for (std::size_t k = 0; k < scan.count; ++k) {
    const ScanBeam& beam = scan.beams[k];
    const double clear_to_m = beam.returned ? beam.range_m - params_.resolution_m : scan.max_range_m;
    if (clear_to_m <= 0.0) continue;
    const Vec2 u = beam_direction(scan, k);
    const double along_m = offset.dot(u);
    if (along_m < 0.0 || along_m > clear_to_m) continue;
    const double across_m = std::fabs(offset.x() * u.y() - offset.y() * u.x());
    if (across_m <= params_.erase_width_m) return true;
  }
  return false;
}

void ObstacleMemory::report_if_settled(const ObstaclePoint& point, ScanUpdate& update) {
  if (point.seen_s - point.anchored_s < params_.static_after_s) return;
  std::size_t cell = 0;
  if (!cell_of(grid_, point.anchor, cell)) return;
  const std::uint64_t bit = std::uint64_t{1} << (cell % kWordBits);
  std::uint64_t& word = occupied_[cell / kWordBits];
  if ((word & bit) != 0u) return;
  // Left unmarked when the list is full, so a later return reports it.
  if (!is_ok(newly_occupied_.push_back(static_cast<std::uint32_t>(cell)))) {
    ++update.cells_deferred;
    return;
  }
  word |= bit;
  ++occupied_count_;
}

void ObstacleMemory::insert(const ProximityScan& scan, const Vec2& point, ScanUpdate& update) {
  const double merge2 = params_.resolution_m * params_.resolution_m;
  std::size_t nearest = points_.size();
  double nearest2 = merge2;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d2 = (points_[i].position - point).squaredNorm();
    if (d2 < nearest2) {
      nearest2 = d2;
      nearest = i;
    }
  }
  if (nearest < points_.size()) {
    ObstaclePoint& p = points_[nearest];
    p.position = point;
    p.seen_s = scan.time_s;
    if ((point - p.anchor).squaredNorm() > merge2) {
      p.anchor = point;
      p.anchored_s = scan.time_s;
    }
    ++update.merged;
    report_if_settled(p, update);
    return;
  }

  const ObstaclePoint fresh{point, scan.time_s, point, scan.time_s};
  if (!points_.full()) {
    (void)points_.push_back(fresh);
    ++update.added;
    report_if_settled(points_[points_.size() - 1], update);
    return;
  }
  const Vec2 sensor = scan.sensor_pose.position();
  std::size_t farthest = 0;
  double farthest2 = -1.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d2 = (points_[i].position - sensor).squaredNorm();
    if (d2 > farthest2) {
      farthest2 = d2;
      farthest = i;
    }
  }
  if ((point - sensor).squaredNorm() >= farthest2) {
    ++update.dropped;
    return;
  }
  points_[farthest] = fresh;
  ++update.replaced;
  report_if_settled(points_[farthest], update);
}

Status ObstacleMemory::add_scan(const ProximityScan& scan, ScanUpdate* update) {
  if (!configured_) return Status::not_configured;
  if (const Status s = validate(scan); !is_ok(s)) return s;
  if (has_scan_ && scan.time_s < last_scan_s_) return Status::invalid_argument;
  has_scan_ = true;
  last_scan_s_ = scan.time_s;

  ScanUpdate local;
  ScanUpdate& u = update != nullptr ? *update : local;
  u = ScanUpdate{};
  u.forgotten = static_cast<std::uint16_t>(forget(scan.time_s));
  std::size_t i = 0;
  while (i < points_.size()) {
    if (erased_by(scan, points_[i].position)) {
      points_.swap_remove(i);
      ++u.erased;
    } else {
      ++i;
    }
  }
  for (std::size_t k = 0; k < scan.count; ++k) {
    if (scan.beams[k].returned) insert(scan, beam_point(scan, k, scan.beams[k].range_m), u);
  }
  return Status::ok;
}

void ObstacleMemory::positions_near(const Vec2& q, double radius_m,
                                    FixedVector<Vec2, kMaxObstaclePoints>& out) const {
  out.clear();
  const double radius2 = radius_m * radius_m;
  for (const ObstaclePoint& p : points_) {
    if ((p.position - q).squaredNorm() < radius2) (void)out.push_back(p.position);
  }
}

void ObstacleMemory::points_near(const Vec2& q, double radius_m, double now_s, double speed_bound_mps,
                                 FixedVector<ObstaclePoint, kMaxObstaclePoints>& out) const {
  out.clear();
  for (const ObstaclePoint& p : points_) {
    const double age_s = std::fmax(0.0, now_s - p.seen_s);
    if ((p.position - q).norm() - speed_bound_mps * age_s < radius_m) (void)out.push_back(p);
  }
}

bool ObstacleMemory::occupied(std::size_t cell) const {
  if (cell >= grid_.cell_count()) return false;
  return ((occupied_[cell / kWordBits] >> (cell % kWordBits)) & 1u) != 0u;
}

}  // namespace dfcov::ctrl
