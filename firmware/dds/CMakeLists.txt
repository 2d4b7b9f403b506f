# The agent's DDS link (dds_link.hpp): ordinary C++17 with a thread, at the edge of the
# firmware. Never linked into the restricted controller library.
add_library(dfcov_dds_link STATIC
  src/dds_link.cpp
  src/domain_claim.cpp
  src/topic_qos.cpp
  src/topics.cpp
  src/partitions.cpp
  src/writer_partition.cpp
  src/partition_groups.cpp
)
target_include_directories(dfcov_dds_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(dfcov_dds_link PUBLIC dfcov_idl dfcov_common CycloneDDS::ddsc Threads::Threads)
dfcov_warnings(dfcov_dds_link)
