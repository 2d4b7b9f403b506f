#pragma once
// Publishers and subscribers in one DDS partition (partitions.hpp): the groups that bind an
// agent id to its writers, and those that carry sensor data to one robot only. Internal to
// DdsLink; negative returns are Cyclone's error codes.
#include <cstdint>

#include <dds/dds.h>

namespace dfcov::dds::detail {

dds_entity_t create_publisher_in(dds_entity_t participant, const char* partition);
dds_entity_t create_subscriber_in(dds_entity_t participant, const char* partition);

// A publisher whose writers reach robot `id` only, and a subscriber to the link's own robot's
// sensor data or to every robot's.
dds_entity_t create_sensor_publisher(dds_entity_t participant, std::uint16_t id);
dds_entity_t create_sensor_subscriber(dds_entity_t participant, bool own_only, std::uint16_t own_id);

}  // namespace dfcov::dds::detail
