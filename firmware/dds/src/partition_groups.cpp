#include "dfcov/dds/detail/partition_groups.hpp"

#include <string>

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

dds_entity_t create_publisher_in(dds_entity_t participant, const char* partition) {
  return create_in_partition(participant, partition, true);
}

dds_entity_t create_subscriber_in(dds_entity_t participant, const char* partition) {
  return create_in_partition(participant, partition, false);
}

dds_entity_t create_sensor_publisher(dds_entity_t participant, std::uint16_t id) {
  return create_publisher_in(participant, sensor_partition(id).c_str());
}

dds_entity_t create_sensor_subscriber(dds_entity_t participant, bool own_only, std::uint16_t own_id) {
  const std::string own = sensor_partition(own_id);
  return create_subscriber_in(participant, own_only ? own.c_str() : kSensorPartitionPattern);
}

}  // namespace dfcov::dds::detail
