#pragma once
// The waypoint search of (2.28) without a pass over the whole map (docs/framework.md §7): the
// map is split into blocks of 16 × 16 cells, and each block remembers the largest d* it held
// when it was last scanned. Between scans d* can only fall (Î only grows) except by the decay
// of persistent tasks, whose worst case is known in closed form, so a block proved covered
// stays skipped until the decay could have uncovered one of its cells. Blocks farther than the
// best candidate found so far are not scanned either. The result is the cell find_waypoint
// would return.
#include <array>
#include <cstdint>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/controller/capacity.hpp"

namespace dfcov::ctrl {

class TaskField;

class WaypointSearch {
 public:
  static constexpr std::int32_t kBlockSideCells = 16;

  // Forgets every block (a new task or a restarted estimate).
  void reset() { known_ = false; }

  // As find_waypoint, for a time-varying task at time now_s.
  bool find(const TaskField& task, const Vec2& from, double threshold, Span<const Vec2> claimed, double exclusion_m,
            double now_s, Vec2& waypoint);

  std::int32_t blocks_scanned() const { return blocks_scanned_; }  // in the last find

 private:
  struct Block {
    double max_desired = 0.0;  // when last scanned
    double scanned_s = 0.0;
  };
  // Blocks of any map that fits kMaxMapCells: ⌈cols/16⌉·⌈rows/16⌉ ≤ cells/16 + 1.
  static constexpr std::size_t kMaxBlocks = kMaxMapCells / 16 + 1;

  bool known_ = false;
  std::int32_t blocks_scanned_ = 0;
  std::array<Block, kMaxBlocks> blocks_{};
};

}  // namespace dfcov::ctrl
