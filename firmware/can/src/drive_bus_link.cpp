#include "dfcov/can_bus/drive_bus_link.hpp"

namespace dfcov::can_bus {

Status DriveBusLink::open(const char* interface_name, drive::RobotBase& base) {
  if (!base.configured()) return Status::not_configured;
  base_ = &base;
  return bus_.open(interface_name, base.node_ids());
}

Status DriveBusLink::service(double now_s) {
  if (base_ == nullptr || !bus_.is_open()) return Status::not_configured;
  receive(now_s);
  return transmit(now_s);
}

void DriveBusLink::receive(double now_s) {
  if (base_ == nullptr || !bus_.is_open()) return;
  ++counters_.services;
  // What a previous service left behind (at its frame limit) is aged against a fresh clock.
  bus_.forget_clock();
  ReceivedFrame received;
  std::size_t n = 0;
  for (; n < kMaxFramesPerService; ++n) {
    const ReceiveOutcome outcome = bus_.receive(received);
    if (outcome != ReceiveOutcome::frame) break;
    // The kernel's receive stamp, in the loop's clock: staleness is judged from when the
    // frame arrived, not from when this loop got round to reading it.
    const double rx_time_s = use_receive_age_ ? now_s - received.age_s : now_s;
    if (is_ok(base_->on_frame(received.frame, rx_time_s))) {
      ++counters_.frames_routed;
    } else {
      ++counters_.frames_refused;
    }
  }
  if (n == kMaxFramesPerService) ++counters_.receive_limit_hits;

  if (bus_.health().take_restart_event()) {
    ++counters_.bus_restarts;
    base_->clear_errors_and_restart(now_s);
  }
}

Status DriveBusLink::transmit(double now_s) {
  if (base_ == nullptr || !bus_.is_open()) return Status::not_configured;
  const Status polled = base_->poll(now_s, outbox_);
  if (bus_.health().can_transmit()) {
    counters_.send_failures += static_cast<std::uint32_t>(bus_.send_all(outbox_.frames()));
    bus_.flush();
  }
  outbox_.clear();
  return polled;
}

}  // namespace dfcov::can_bus
