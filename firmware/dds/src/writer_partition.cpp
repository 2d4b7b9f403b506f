// Asks Cyclone for the partition of a matched writer (its publisher's QoS travels with it in
// discovery, protected by DDS Security when that is on).
#include <dds/dds.h>

#include "dfcov/dds/detail/writer_partitions.hpp"
#include "dfcov/dds/partitions.hpp"

namespace dfcov::dds::detail {

WriterPartitions::Binding look_up_writer_partition(std::int32_t reader, std::uint64_t writer) {
  WriterPartitions::Binding b;
  dds_builtintopic_endpoint_t* data = dds_get_matched_publication_data(reader, writer);
  if (data == nullptr) return b;
  b.known = true;
  uint32_t n = 0;
  char** names = nullptr;
  if (data->qos != nullptr && dds_qget_partition(data->qos, &n, &names)) {
    // Exactly one partition: a writer in two would speak for two agents.
    if (n == 1) b.id = agent_of_partition(names[0]);
    for (uint32_t i = 0; i < n; ++i) dds_free(names[i]);
    dds_free(names);
  }
  dds_builtintopic_free_endpoint(data);
  return b;
}

}  // namespace dfcov::dds::detail
