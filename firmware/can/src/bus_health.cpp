#include "dfcov/can_bus/bus_health.hpp"

#include <linux/can/error.h>

namespace dfcov::can_bus {

const char* bus_state_name(BusState state) {
  switch (state) {
    case BusState::error_active: return "error_active";
    case BusState::error_warning: return "error_warning";
    case BusState::error_passive: return "error_passive";
    case BusState::bus_off: return "bus_off";
  }
  return "unknown";
}

void BusHealth::on_error_frame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data) {
  ++counters_.error_frames;
  if ((error_class & CAN_ERR_TX_TIMEOUT) != 0U) ++counters_.tx_timeouts;
  if ((error_class & CAN_ERR_PROT) != 0U) ++counters_.protocol_violations;
  if ((error_class & CAN_ERR_ACK) != 0U) ++counters_.no_acks;
  if ((error_class & CAN_ERR_CRTL) != 0U) {
    ++counters_.controller_problems;
    const std::uint8_t crtl = data[1];
    if ((crtl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0U) ++counters_.rx_overflows;
    // One frame may report several levels; the worst one is the state. A bus-off controller
    // only leaves that state through a restart.
    if (state_ != BusState::bus_off) {
      if ((crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
        state_ = BusState::error_passive;
      } else if ((crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
        state_ = BusState::error_warning;
      } else if ((crtl & CAN_ERR_CRTL_ACTIVE) != 0U) {
        state_ = BusState::error_active;
      }
    }
  }
  if ((error_class & CAN_ERR_BUSOFF) != 0U) {
    if (state_ != BusState::bus_off) ++counters_.bus_off_events;
    state_ = BusState::bus_off;
  }
  if ((error_class & CAN_ERR_RESTARTED) != 0U) {
    ++counters_.restarts;
    if (state_ == BusState::bus_off) restart_pending_ = true;
    state_ = BusState::error_active;
  }
}

bool BusHealth::take_restart_event() {
  const bool pending = restart_pending_;
  restart_pending_ = false;
  return pending;
}

}  // namespace dfcov::can_bus
