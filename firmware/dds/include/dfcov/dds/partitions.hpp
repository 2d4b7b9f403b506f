#pragma once
// The DDS partitions that bind an agent id to the writer that speaks for it.
//
// DDS Security grants publish rights per topic and partition, never per key, so a robot's
// right to speak only for itself is expressed as a partition: every writer of a topic keyed by
// the writing agent (AgentPose, StepDone, ...) publishes in "dfcov.agent.<id>", and readers
// subscribe to "dfcov.agent.*". The permissions document lets robot <id> publish only in its
// own partition (scripts/make-test-pki.sh, docs/security.md), and a receiver drops any sample
// whose id differs from the partition of the writer it came from. Without Security the same
// partitions are used (nothing is enforced then: anyone may write in any partition, but a
// mismatch is still dropped and counted).
//
// Sensor data (MocapPose, ProximityScan) goes the other way: the simulator writes it for one
// robot in "dfcov.sensor.<id>" (a writer per robot), and a robot's reader subscribes only to its
// own, so DDS never sends a robot the other robots' fixes. With one topic in the default
// partition every fix reached every robot, to be dropped there: 32 robots at 20 Hz made
// 20,480 datagrams a second out of the simulator where 640 carry what is used.
// Everything else travels in the default partition.
#include <cstdint>
#include <optional>
#include <string>

namespace dfcov::dds {

inline constexpr const char* kAgentPartitionPrefix = "dfcov.agent.";
// What the readers of agent-keyed topics subscribe to (Cyclone matches wildcards on readers).
inline constexpr const char* kAgentPartitionPattern = "dfcov.agent.*";

inline constexpr const char* kSensorPartitionPrefix = "dfcov.sensor.";
// What a reader of every robot's sensor data subscribes to (the simulator's own tools).
inline constexpr const char* kSensorPartitionPattern = "dfcov.sensor.*";

// "dfcov.agent.<id>".
std::string agent_partition(std::uint16_t agent_id);
// "dfcov.sensor.<id>".
std::string sensor_partition(std::uint16_t agent_id);

// The agent id a partition name binds ("dfcov.agent.7" -> 7), or nothing for any other name
// (no prefix, no digits, trailing characters, leading zeros, beyond 65535).
std::optional<std::uint16_t> agent_of_partition(const char* name);

}  // namespace dfcov::dds
