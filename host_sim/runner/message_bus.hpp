#pragma once
// The simulated radio of the in-process mode: every message an agent tells reaches each other
// live agent within R_com after the scenario's delay, unless the loss draw drops it. Draws come
// from a seeded generator, so a run repeats exactly.
//
// Connectivity messages keep their own queue, timed in consensus rounds rather than seconds:
// several rounds fall in one control period, and a round's messages are due at a later round
// (RoundTiming), never at a tick.
#include <cstdint>
#include <deque>
#include <random>

#include "dfcov/controller/agent_controller.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct Message {
  enum class Kind : std::uint8_t { sample, claim, tile, connectivity } kind = Kind::sample;
  double due_s = 0.0;
  std::int64_t due_round = 0;  // connectivity only: the round that hands it over
  std::size_t receiver = 0;
  ctrl::CoverageSample sample{};
  ctrl::WaypointClaim claim{};
  ctrl::CoverageTile tile{};
  ctrl::ConnectivityMessage connectivity{};
};

class MessageBus {
 public:
  explicit MessageBus(const CommsSpec& comms);

  // Queues `message` (receiver and due time are set here) for every receiver in range.
  void broadcast(Message message, std::size_t sender, double now_s, const std::vector<Vec2>& positions,
                 const std::vector<bool>& alive);
  // Hands every message due by now_s to `deliver(message)`, in the order they were sent.
  template <typename Deliver>
  void deliver_due(double now_s, Deliver&& deliver) {
    while (!queue_.empty() && queue_.front().due_s <= now_s) {
      deliver(queue_.front());
      queue_.pop_front();
    }
  }

  // The same for a connectivity message, due at round `due_round` (global round index).
  void broadcast_round(Message message, std::size_t sender, std::int64_t due_round,
                       const std::vector<Vec2>& positions, const std::vector<bool>& alive);
  template <typename Deliver>
  void deliver_round_due(std::int64_t round, Deliver&& deliver) {
    while (!round_queue_.empty() && round_queue_.front().due_round <= round) {
      deliver(round_queue_.front());
      round_queue_.pop_front();
    }
  }

  std::int64_t sent() const { return sent_; }
  std::int64_t lost() const { return lost_; }
  std::int64_t out_of_range() const { return out_of_range_; }

 private:
  CommsSpec comms_;
  std::mt19937_64 random_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  // Counts one delivery and decides it: out of range, lost, or on its way.
  bool reaches(std::size_t sender, std::size_t receiver, const std::vector<Vec2>& positions);

  std::deque<Message> queue_;  // due times never decrease: one delay for every message
  std::deque<Message> round_queue_;  // the same in rounds
  std::int64_t sent_ = 0;
  std::int64_t lost_ = 0;
  std::int64_t out_of_range_ = 0;
};

}  // namespace dfcov::sim
