#pragma once
// The simulated radio of the in-process mode: every message an agent tells reaches each other
// live agent within R_com after the scenario's delay, unless the loss draw drops it. Draws come
// from a seeded generator, so a run repeats exactly.
//
// Connectivity messages keep their own queue, timed in consensus rounds rather than seconds:
// several rounds fall in one control period, and a round's messages are due at a later round
// (RoundTiming), never at a tick.
#include <cstdint>
#include <random>
#include <vector>

#include "dfcov/controller/agent_controller.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct Message {
  enum class Kind : std::uint8_t { sample, claim, tile, connectivity } kind = Kind::sample;
  ctrl::CoverageSample sample{};
  ctrl::WaypointClaim claim{};
  ctrl::CoverageTile tile{};
  ctrl::ConnectivityMessage connectivity{};
};

// Messages in the order they were sent, each stored once however many receivers it has (a
// Message holds a whole tile), in buffers reused from step to step: a team step allocates
// nothing once the queue has grown to its working size.
class DeliveryQueue {
 public:
  // Stores `message` for the deliveries queued after it; `due` is a time or a round.
  void store(const Message& message) { messages_.push_back(message); }
  void queue(double due, std::size_t receiver) { deliveries_.push_back({due, receiver, messages_.size() - 1}); }

  // Hands every delivery due by `now` to `deliver(receiver, message)`; due values never
  // decrease, since every message waits the same delay.
  template <typename Deliver>
  void deliver_due(double now, Deliver&& deliver) {
    while (next_ < deliveries_.size() && deliveries_[next_].due <= now) {
      const Delivery& d = deliveries_[next_++];
      deliver(d.receiver, messages_[d.message]);
    }
    drop_delivered();
  }

 private:
  struct Delivery {
    double due;
    std::size_t receiver;
    std::size_t message;  // index into messages_
  };
  void drop_delivered();

  std::vector<Message> messages_;
  std::vector<Delivery> deliveries_;
  std::size_t next_ = 0;  // the first delivery not yet handed over
};

class MessageBus {
 public:
  explicit MessageBus(const CommsSpec& comms);

  // Queues `message` for every receiver in range, due after the scenario's delay.
  void broadcast(const Message& message, std::size_t sender, double now_s, const std::vector<Vec2>& positions,
                 const std::vector<bool>& alive);
  // Hands every message due by now_s to `deliver(receiver, message)`, in the order they were sent.
  template <typename Deliver>
  void deliver_due(double now_s, Deliver&& deliver) {
    queue_.deliver_due(now_s, deliver);
  }

  // The same for a connectivity message, due at round `due_round` (global round index).
  void broadcast_round(const Message& message, std::size_t sender, std::int64_t due_round,
                       const std::vector<Vec2>& positions, const std::vector<bool>& alive);
  template <typename Deliver>
  void deliver_round_due(std::int64_t round, Deliver&& deliver) {
    round_queue_.deliver_due(static_cast<double>(round), deliver);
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
  void queue_for_receivers(DeliveryQueue& queue, const Message& message, double due, std::size_t sender,
                           const std::vector<Vec2>& positions, const std::vector<bool>& alive);

  DeliveryQueue queue_;        // due in seconds
  DeliveryQueue round_queue_;  // due in rounds (exact in a double up to 2^53)
  std::int64_t sent_ = 0;
  std::int64_t lost_ = 0;
  std::int64_t out_of_range_ = 0;
};

}  // namespace dfcov::sim
