#pragma once
// Every capacity of the controller, fixed at compile time. A board build may lower them
// (e.g. -DDFCOV_MAX_MAP_CELLS=16384); the map, team and mission chosen at run time must fit.
#include <cstddef>

#ifndef DFCOV_MAX_MAP_CELLS
#define DFCOV_MAX_MAP_CELLS 65536  // e.g. 256 × 256 cells: 100 m × 100 m at 0.4 m
#endif
#ifndef DFCOV_MAX_NEIGHBOURS
#define DFCOV_MAX_NEIGHBOURS 32
#endif
#ifndef DFCOV_MAX_TARGETS
#define DFCOV_MAX_TARGETS 16
#endif
#ifndef DFCOV_MAX_OBSTACLE_POINTS
#define DFCOV_MAX_OBSTACLE_POINTS 256  // sensed obstacle points one agent remembers
#endif
#ifndef DFCOV_MAX_SCAN_BEAMS
#define DFCOV_MAX_SCAN_BEAMS 32  // beams of one proximity scan: idl/dfcov.idl kMaxProximityRays
#endif

namespace dfcov::ctrl {

inline constexpr std::size_t kMaxMapCells = DFCOV_MAX_MAP_CELLS;
inline constexpr std::size_t kMaxNeighbours = DFCOV_MAX_NEIGHBOURS;
inline constexpr std::size_t kMaxTargets = DFCOV_MAX_TARGETS;
inline constexpr std::size_t kMaxObstaclePoints = DFCOV_MAX_OBSTACLE_POINTS;
inline constexpr std::size_t kMaxScanBeams = DFCOV_MAX_SCAN_BEAMS;

// The alignment of the large per-cell buffers that the row kernels stream through: a cache line
// on the x86-64 and Arm cores we target, so their timing does not depend on what comes before
// them in a class.
inline constexpr std::size_t kHotBufferAlign = 64;

}  // namespace dfcov::ctrl
