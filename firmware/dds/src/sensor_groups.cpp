// The publishers and subscribers that carry sensor data to one robot only (partitions.hpp).
#include <string>

#include "dfcov/dds/detail/channel.hpp"
#include "dfcov/dds/partitions.hpp"

namespace dfcov::dds::detail {
namespace {

dds_entity_t create_in_partition(dds_entity_t participant, const char* partition, bool publisher) {
  const char* names[] = {partition};
  dds_qos_t* qos = dds_create_qos();
  dds_qset_partition(qos, 1, names);
  const dds_entity_t entity = publisher ? dds_create_publisher(participant, qos, nullptr)
                                        : dds_create_subscriber(participant, qos, nullptr);
  dds_delete_qos(qos);
  return entity;
}

}  // namespace

dds_entity_t create_sensor_publisher(dds_entity_t participant, std::uint16_t id) {
  return create_in_partition(participant, sensor_partition(id).c_str(), true);
}

dds_entity_t create_sensor_subscriber(dds_entity_t participant, bool own_only, std::uint16_t own_id) {
  const std::string own = sensor_partition(own_id);
  return create_in_partition(participant, own_only ? own.c_str() : kSensorPartitionPattern, false);
}

}  // namespace dfcov::dds::detail
