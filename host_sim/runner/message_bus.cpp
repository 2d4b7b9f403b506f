#include "runner/message_bus.hpp"

namespace dfcov::sim {

MessageBus::MessageBus(const CommsSpec& comms) : comms_(comms), random_(comms.seed) {}

void MessageBus::broadcast(Message message, std::size_t sender, double now_s,
                           const std::vector<Vec2>& positions, const std::vector<bool>& alive) {
  message.due_s = now_s + comms_.delay_s;
  for (std::size_t receiver = 0; receiver < positions.size(); ++receiver) {
    if (receiver == sender || !alive[receiver] || !reaches(sender, receiver, positions)) continue;
    message.receiver = receiver;
    queue_.push_back(message);
  }
}

void MessageBus::broadcast_round(Message message, std::size_t sender, std::int64_t due_round,
                                 const std::vector<Vec2>& positions, const std::vector<bool>& alive) {
  message.due_round = due_round;
  for (std::size_t receiver = 0; receiver < positions.size(); ++receiver) {
    if (receiver == sender || !alive[receiver] || !reaches(sender, receiver, positions)) continue;
    message.receiver = receiver;
    round_queue_.push_back(message);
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
