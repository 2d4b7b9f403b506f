#include "runner/message_bus.hpp"

#include <algorithm>

namespace dfcov::sim {

void DeliveryQueue::drop_delivered() {
  if (next_ == deliveries_.size()) {
    messages_.clear();
    deliveries_.clear();
    next_ = 0;
    return;
  }
  // With a delay, the queue is rarely empty: move what is pending to the front once the
  // delivered part is the larger, so the buffers stay about twice the messages in flight.
  if (next_ < 256 || next_ < deliveries_.size() - next_) return;
  const std::size_t first_message = deliveries_[next_].message;
  messages_.erase(messages_.begin(), messages_.begin() + static_cast<std::ptrdiff_t>(first_message));
  deliveries_.erase(deliveries_.begin(), deliveries_.begin() + static_cast<std::ptrdiff_t>(next_));
  for (Delivery& d : deliveries_) d.message -= first_message;
  next_ = 0;
}

MessageBus::MessageBus(const CommsSpec& comms) : comms_(comms), random_(comms.seed) {}

void MessageBus::broadcast(const Message& message, std::size_t sender, double now_s,
                           const std::vector<Vec2>& positions, const std::vector<bool>& alive) {
  queue_for_receivers(queue_, message, now_s + comms_.delay_s, sender, positions, alive);
}

void MessageBus::broadcast_round(const Message& message, std::size_t sender, std::int64_t due_round,
                                 const std::vector<Vec2>& positions, const std::vector<bool>& alive) {
  queue_for_receivers(round_queue_, message, static_cast<double>(due_round), sender, positions, alive);
}

void MessageBus::queue_for_receivers(DeliveryQueue& queue, const Message& message, double due, std::size_t sender,
                                     const std::vector<Vec2>& positions, const std::vector<bool>& alive) {
  bool stored = false;
  for (std::size_t receiver = 0; receiver < positions.size(); ++receiver) {
    if (receiver == sender || !alive[receiver] || !reaches(sender, receiver, positions)) continue;
    if (!stored) queue.store(message);
    stored = true;
    queue.queue(due, receiver);
  }
}

bool MessageBus::reaches(std::size_t sender, std::size_t receiver, const std::vector<Vec2>& positions) {
  ++sent_;
  if (comms_.range_m > 0.0 && (positions[receiver] - positions[sender]).norm() > comms_.range_m) {
    ++out_of_range_;
    return false;
  }
  if (comms_.loss_probability > 0.0 && unit_(random_) < comms_.loss_probability) {
    ++lost_;
    return false;
  }
  return true;
}

}  // namespace dfcov::sim
