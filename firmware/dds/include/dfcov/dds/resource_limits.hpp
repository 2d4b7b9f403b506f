#pragma once
// How many instances a reader of each topic keeps (docs/dds.md, "Resource limits"). Without a
// limit Cyclone keeps every instance any participant registers, so a flood of made-up keys (an
// AgentPose for every id from 0 to 65535, tiles for every column) grows the robot's memory
// without bound. With one, the reader refuses the instances beyond it and counts them
// (TopicCounters::limit_rejected). Each limit is several times what a full team uses; a flood
// that fills it can still hide a real newcomer, which only DDS Security stops (docs/security.md).
#include <cstddef>
#include <cstdint>

#include "dfcov/dds/topics.hpp"

namespace dfcov::dds {

// Agent-keyed topics (one instance per agent id): 8 × the controller's team capacity (32 + 1),
// rounded up; also the EStop targets.
inline constexpr std::int32_t kMaxAgentInstances = 256;
// Robots one publisher of sensor data can address (LinkConfig::sensor_targets): one writer each.
inline constexpr std::size_t kMaxSensorTargets = static_cast<std::size_t>(kMaxAgentInstances);
// CoverageTile, one instance per (sender, tile): 64 senders' full maps of 256 tiles (65,536
// cells, the controller's default map capacity).
inline constexpr std::int32_t kMaxCoverageTileInstances = 64 * 256;
// Mission has no key (one instance). DensityTile has one instance per place on the map, and an
// instance stays while its writer lives: a map has at most 256 tiles, but maps of other shapes
// put theirs at other places, and every place that some map of 65,536 cells can use is 9,602
// (test_resource_limits), rounded up to 38 × 256.
inline constexpr std::int32_t kMaxDensityTileInstances = 38 * 256;

std::int32_t max_reader_instances(Topic topic);

}  // namespace dfcov::dds
