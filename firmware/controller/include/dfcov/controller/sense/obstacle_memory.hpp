#pragma once
// What an agent remembers of the obstacles it has sensed (thesis Ch. 3): a bounded set of world
// points, each a beam's return. The agent knows nothing of obstacles in advance; the barrier
// (decide/obstacle_term.hpp) and the step guard act on these points only.
//
// How a scan changes the memory (add_scan), in this order:
//   1. forget: points not seen again for timeout_s are dropped;
//   2. erase: every beam has looked through free space from the sensor up to its return (less
//      resolution_m, so the surface it hit is kept) or up to the maximum range; a remembered
//      point within erase_width_m of that stretch is no longer there (a moving obstacle that
//      went away, or a stale return) and is dropped. erase_width_m ≤ resolution_m/2 keeps the
//      true surface: for a straight wall, a beam can only erase a real point of it when the
//      sensor is within resolution_m/4 of the wall, far inside any safety radius;
//   3. insert: a return within resolution_m of a remembered point replaces it (newest
//      position, newest time: a moving obstacle is followed, never remembered farther than it
//      was seen); otherwise it is a new point. When the memory is full, the point farthest
//      from the sensor gives way, unless the new return is itself the farthest: then the
//      return is dropped. Near points are what the barrier and the guard need.
// Steps 2 and 3 use the scan as a whole: the beams of one scan never erase its own returns.
//
// Occupied cells (σ = 0): a cell is reported once, when a point inside it has stayed within
// resolution_m of one place for static_after_s (0: at its first return). A moving obstacle
// therefore leaves no trail of σ = 0 cells behind it, unless it moves slower than about
// resolution_m per static_after_s.
//
// A scan that fails validate(), or is older than the last one added, is rejected with its
// Status before anything changes.
#include <array>
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/sense/proximity_scan.hpp"

namespace dfcov::ctrl {

struct ObstacleMemoryParams {
  double resolution_m = 0.1;     // returns closer than this to a point refresh it
  double erase_width_m = 0.05;   // a beam clears points within this of its line, ≤ resolution_m/2
  double timeout_s = 1.0;        // a point not seen again for this long is forgotten, > 0
  double static_after_s = 1.0;   // a point settled this long marks its cell occupied, ≥ 0
};

Status validate(const ObstacleMemoryParams& params);

struct ObstaclePoint {
  Vec2 position = Vec2::Zero();  // the latest return merged into it
  double seen_s = 0.0;           // time of that return
  Vec2 anchor = Vec2::Zero();    // where it settled (within resolution_m since anchored_s)
  double anchored_s = 0.0;
};

// What one add_scan did, for logs and tests.
struct ScanUpdate {
  std::uint16_t forgotten = 0;
  std::uint16_t erased = 0;
  std::uint16_t merged = 0;
  std::uint16_t added = 0;
  std::uint16_t replaced = 0;  // added in place of the farthest point
  std::uint16_t dropped = 0;   // returns not kept: the memory was full of nearer points
  std::uint16_t cells_deferred = 0;  // occupied cells left for a later scan (list full)
};

class ObstacleMemory {
 public:
  // The grid is the agent's map (for occupied cells). Clears the memory.
  Status configure(const ObstacleMemoryParams& params, const GridSpec& grid);

  Status add_scan(const ProximityScan& scan, ScanUpdate* update = nullptr);
  // Drops the points not seen since now_s − timeout_s; returns how many.
  std::size_t forget(double now_s);

  Span<const ObstaclePoint> points() const { return points_.view(); }

  // Every remembered position within radius_m of q (the barrier's points).
  void positions_near(const Vec2& q, double radius_m, FixedVector<Vec2, kMaxObstaclePoints>& out) const;
  // Every point that may now be within radius_m of q if its obstacle has moved at up to
  // speed_bound_mps since it was seen: ‖p − q‖ − v·(now_s − seen_s) < radius_m (the guard's).
  void points_near(const Vec2& q, double radius_m, double now_s, double speed_bound_mps,
                   FixedVector<ObstaclePoint, kMaxObstaclePoints>& out) const;

  // Cells reported occupied since the last clear_newly_occupied_cells(), as map indices.
  Span<const std::uint32_t> newly_occupied_cells() const { return newly_occupied_.view(); }
  void clear_newly_occupied_cells() { newly_occupied_.clear(); }
  // Whether the cell has ever been reported occupied.
  bool occupied(std::size_t cell) const;
  // How many cells have been reported occupied since configure (the tile path skips its
  // per-cell pass while there are none).
  std::size_t occupied_count() const { return occupied_count_; }

 private:
  static constexpr std::size_t kWordBits = 64;
  static constexpr std::size_t kOccupiedWords = (kMaxMapCells + kWordBits - 1) / kWordBits;

  bool erased_by(const ProximityScan& scan, const Vec2& point) const;
  void insert(const ProximityScan& scan, const Vec2& point, ScanUpdate& update);
  void report_if_settled(const ObstaclePoint& point, ScanUpdate& update);

  ObstacleMemoryParams params_{};
  GridSpec grid_{};
  bool configured_ = false;
  bool has_scan_ = false;
  double last_scan_s_ = 0.0;
  FixedVector<ObstaclePoint, kMaxObstaclePoints> points_{};
  FixedVector<std::uint32_t, kMaxObstaclePoints> newly_occupied_{};
  std::array<std::uint64_t, kOccupiedWords> occupied_{};
  std::size_t occupied_count_ = 0;
};

}  // namespace dfcov::ctrl
