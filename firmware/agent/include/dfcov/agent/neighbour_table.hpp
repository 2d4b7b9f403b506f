#pragma once
// What this agent knows of its neighbours, built from their AgentDescriptor and AgentPose
// broadcasts (converted to the plain structs below first), and the gate every other message
// from them (samples, tiles, claims) passes. Fixed capacity, no heap: restricted code.
//
// Rules (docs/agent.md):
//  - a descriptor makes an agent known; a pose of an agent not known yet is rejected
//    (unknown_id) for everything but safety: descriptors are reliable and transient-local, so
//    the next pose after it arrives is used, but until then (a lossy radio delays it by
//    seconds) the body is still avoided, as a non-covering neighbour with the speed bound
//    TableParams::stranger_limits, for timeout_s after its last pose (at most
//    kStrangerCapacity such bodies; the one heard least recently gives way);
//  - per id, time only moves forward (stale), and a stamp more than one period ahead of now
//    (future) or older than neighbour_timeout_s (too_old) is rejected;
//  - not heard for neighbour_timeout_s: covering = false, still avoided at its last pose;
//    not heard for forget_after_s (10 × timeout by default): not given to the controller at all
//    (the descriptor is kept, so it is used again when it speaks again) until a new agent needs
//    its slot in a full table;
//  - range_m > 0: an agent farther than range_m from our pose is not given to the controller,
//    and its samples, tiles and claims are dropped (out_of_range).
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/geometry.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/agent/input_verdict.hpp"
#include "dfcov/controller/agent_controller.hpp"

namespace dfcov::agent {

inline constexpr std::size_t kNeighbourCapacity = ctrl::kMaxNeighbours;
// Bodies heard from before their descriptor arrived (see the rules above).
inline constexpr std::size_t kStrangerCapacity = 8;

struct NeighbourDescriptor {
  std::uint16_t id = 0;
  ctrl::AdfParams adf{};
  ctrl::DynamicsKind dynamics = ctrl::DynamicsKind::single_integrator;
  double max_speed_mps = 0.0;
  double max_turn_radps = 0.0;
  double collision_radius_m = 0.0;
  double comms_radius_m = 0.0;
};

struct NeighbourPose {
  std::uint16_t id = 0;
  double time_s = 0.0;
  Pose pose{};
  std::uint8_t mode = 0;
};

struct TableParams {
  std::uint16_t own_id = 0;
  double period_s = 0.05;
  double timeout_s = 1.0;
  double forget_after_s = 10.0;
  double range_m = 0.0;  // 0 = unlimited
  // The limits assumed for a body whose descriptor has not arrived: the guards widen its pose
  // by age·max_speed_mps. The launcher's choice is twice the agent's own (agent_loop.cpp).
  ctrl::Limits stranger_limits{};
  // How far two robots' clocks may disagree (wall time base: twice the clock error bound,
  // docs/time-base.md; 0 on the simulator's clock): a pose is aged by this much more, and a
  // stamp this much ahead is not yet from the future.
  double clock_disagreement_s = 0.0;
};

// Checks a message's stamp against now: future beyond one period, older than the timeout.
Verdict check_stamp(const TableParams& params, double time_s, double now_s);

class NeighbourTable {
 public:
  Status configure(const TableParams& params);
  const TableParams& params() const { return params_; }

  // Known from now_s on. A full table gives the slot of an agent silent for forget_after_s
  // (no pose since, or since its descriptor) to the newcomer; without one: table_full.
  Verdict add_descriptor(const NeighbourDescriptor& descriptor, double now_s);
  Verdict add_pose(const NeighbourPose& pose, double now_s);
  // The gate of a sample/tile/claim from `id` stamped time_s. `last_time_s`, when given,
  // is that stream's per-id last accepted time (samples and claims): not newer is stale and
  // an accepted stamp is stored.
  Verdict admit(std::uint16_t id, double time_s, double now_s) const;
  Verdict admit_sample(std::uint16_t id, double time_s, double now_s);
  Verdict admit_claim(std::uint16_t id, double time_s, double now_s);

  // Our own pose: the centre of the range filter.
  void set_own_pose(const Pose& pose) { own_pose_ = pose; }
  // The neighbours for the controller's tick at now_s (valid until the next call).
  Span<const ctrl::NeighbourState> neighbours(double now_s);

  std::size_t known() const { return entries_.size(); }
  // Bodies avoided now without a descriptor.
  std::size_t strangers() const { return strangers_.size(); }
  std::uint64_t evictions() const { return evictions_; }
  // Null when the id is not known.
  const NeighbourDescriptor* descriptor(std::uint16_t id) const;
  void clear();

 private:
  struct Entry {
    NeighbourDescriptor descriptor{};
    bool has_pose = false;
    NeighbourPose pose{};
    bool has_sample = false;
    double last_sample_s = 0.0;
    bool has_claim = false;
    double last_claim_s = 0.0;
    double added_s = 0.0;  // when its descriptor arrived
  };
  Entry* find(std::uint16_t id);
  const Entry* find(std::uint16_t id) const;
  bool in_range(const Pose& pose) const;
  void note_stranger(const NeighbourPose& pose, double now_s);
  void forget_stranger(std::uint16_t id);

  TableParams params_{};
  Pose own_pose_{};
  FixedVector<Entry, kNeighbourCapacity> entries_{};
  FixedVector<NeighbourPose, kStrangerCapacity> strangers_{};
  FixedVector<ctrl::NeighbourState, kNeighbourCapacity + kStrangerCapacity> states_{};
  std::uint64_t evictions_ = 0;
};

}  // namespace dfcov::agent
