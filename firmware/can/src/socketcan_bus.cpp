#include "dfcov/can_bus/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dfcov::can_bus {
namespace {

double realtime_now_s() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// The kernel's frame from a checked can::Frame (send() has refused extended ids and long DLCs).
can_frame to_raw(const can::Frame& frame) {
  can_frame raw{};
  raw.can_id = frame.id & CAN_SFF_MASK;
  raw.len = frame.length;
  std::memcpy(raw.data, frame.data.data(), sizeof(raw.data));
  return raw;
}

}  // namespace

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  queue_.clear();
  received_.count = 0;
  received_.next = 0;
}

Status SocketCanBus::open(const char* interface_name, Span<const std::uint8_t> node_ids) {
  close();
  if (interface_name == nullptr || std::strlen(interface_name) >= IFNAMSIZ ||
      node_ids.size() > kMaxFilteredNodes) {
    return Status::invalid_argument;
  }
  for (const std::uint8_t node : node_ids) {
    if (node > can::kMaxNodeId) return Status::invalid_argument;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    last_errno_ = errno;
    return last_errno_ == EAFNOSUPPORT ? Status::not_configured : Status::invalid_argument;
  }
  ifreq request{};
  std::strncpy(request.ifr_name, interface_name, IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &request) < 0) {
    last_errno_ = errno;
    ::close(fd);
    return Status::invalid_argument;
  }

  // Standard data frames of our nodes only: the id mask keeps the node bits and the flag bits,
  // so remote and extended frames with matching low bits are not passed either.
  can_filter filters[kMaxFilteredNodes]{};
  std::size_t filter_count = 0;
  for (const std::uint8_t node : node_ids) {
    filters[filter_count].can_id = static_cast<canid_t>(node) << 5;
    filters[filter_count].can_mask = 0x7E0U | CAN_EFF_FLAG | CAN_RTR_FLAG;
    ++filter_count;
  }
  if (filter_count == 0) {
    filters[0].can_id = 0;
    filters[0].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG;
    filter_count = 1;
  }
  const can_err_mask_t error_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT |
                                    CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                                    CAN_ERR_RESTARTED;
  const int enable = 1;
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = request.ifr_ifindex;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   static_cast<socklen_t>(filter_count * sizeof(can_filter))) < 0 ||
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof(error_mask)) < 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &enable, sizeof(enable)) < 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &enable, sizeof(enable)) < 0 ||
      ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) < 0) {
    last_errno_ = errno;
    ::close(fd);
    return Status::invalid_argument;
  }
  fd_ = fd;
  health_ = BusHealth{};
  return Status::ok;
}

ReceiveOutcome SocketCanBus::refill() {
  ReceiveBatch& b = received_;
  b.count = 0;
  b.next = 0;
  for (std::size_t i = 0; i < kReceiveBatchFrames; ++i) {
    b.io[i] = iovec{&b.frames[i], sizeof(can_frame)};
    msghdr& m = b.headers[i].msg_hdr;
    m = msghdr{};
    m.msg_iov = &b.io[i];
    m.msg_iovlen = 1;
    m.msg_control = b.control[i].data();
    m.msg_controllen = b.control[i].size();
    b.headers[i].msg_len = 0;
  }
  const int n = ::recvmmsg(fd_, b.headers.data(), static_cast<unsigned int>(kReceiveBatchFrames), MSG_DONTWAIT,
                           nullptr);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      clock_valid_ = false;  // drained: the next frame starts a new burst
      return ReceiveOutcome::nothing;
    }
    last_errno_ = errno;
    ++counters_.receive_errors;
    return ReceiveOutcome::error;
  }
  b.count = static_cast<std::size_t>(n);
  return b.count > 0 ? ReceiveOutcome::frame : ReceiveOutcome::nothing;
}

ReceiveOutcome SocketCanBus::receive(ReceivedFrame& out) {
  if (fd_ < 0) return ReceiveOutcome::error;
  for (std::size_t skipped = 0;; ++skipped) {
    if (skipped == kMaxSkippedPerReceive) {
      ++counters_.skip_limit_hits;
      return ReceiveOutcome::nothing;  // the rest waits for the next call
    }
    if (received_.next == received_.count) {
      const ReceiveOutcome filled = refill();
      if (filled != ReceiveOutcome::frame) return filled;
    }
    const std::size_t i = received_.next++;
    const can_frame& raw = received_.frames[i];
    msghdr& message = received_.headers[i].msg_hdr;
    if (received_.headers[i].msg_len != sizeof(raw)) {
      ++counters_.frames_rejected;
      continue;
    }
    if ((raw.can_id & CAN_ERR_FLAG) != 0U) {
      std::array<std::uint8_t, 8> data{};
      std::memcpy(data.data(), raw.data, data.size());
      const BusState before = health_.state();
      health_.on_error_frame(raw.can_id & CAN_ERR_MASK, data);
      if (health_.state() == BusState::bus_off && before != BusState::bus_off) queue_.clear();
      continue;
    }
    if ((raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0U || raw.len > CAN_MAX_DLEN) {
      ++counters_.frames_rejected;
      continue;
    }
    out.frame.id = raw.can_id & CAN_SFF_MASK;
    out.frame.length = raw.len;
    std::memcpy(out.frame.data.data(), raw.data, out.frame.data.size());
    out.age_s = 0.0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped = 0;
        std::memcpy(&dropped, CMSG_DATA(c), sizeof(dropped));
        counters_.frames_dropped_by_kernel = dropped;
      } else if (c->cmsg_type == SO_TIMESTAMP && measure_ages_) {
        timeval stamp{};
        std::memcpy(&stamp, CMSG_DATA(c), sizeof(stamp));
        const double received_s =
            static_cast<double>(stamp.tv_sec) + 1e-6 * static_cast<double>(stamp.tv_usec);
        if (!clock_valid_ || received_s > clock_s_) {
          clock_s_ = realtime_now_s();
          clock_valid_ = true;
        }
        const double age_s = clock_s_ - received_s;
        out.age_s = age_s > 0.0 ? age_s : 0.0;
      }
    }
    ++counters_.frames_received;
    return ReceiveOutcome::frame;
  }
}

bool SocketCanBus::write_now(const can::Frame& frame) {
  const can_frame raw = to_raw(frame);
  const ssize_t n = ::write(fd_, &raw, sizeof(raw));
  if (n == static_cast<ssize_t>(sizeof(raw))) {
    ++counters_.frames_sent;
    return true;
  }
  last_errno_ = n < 0 ? errno : EIO;
  return false;
}

Status SocketCanBus::send(const can::Frame& frame) {
  if (fd_ < 0) return Status::not_configured;
  if (frame.id > CAN_SFF_MASK || frame.length > CAN_MAX_DLEN) return Status::invalid_argument;
  if (!health_.can_transmit()) return Status::not_configured;
  // Behind a queue a frame must wait its turn, or a newer set-point could overtake an older
  // command of another kind and reorder the bring-up.
  if (!queue_.empty()) {
    queue_.push(frame);
    ++counters_.frames_queued;
    flush();
    return Status::ok;
  }
  if (write_now(frame)) return Status::ok;
  if (last_errno_ == ENOBUFS || last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK) {
    queue_.push(frame);
    ++counters_.frames_queued;
    return Status::ok;
  }
  ++counters_.send_errors;
  return Status::invalid_argument;
}

bool SocketCanBus::can_go_now(const can::Frame& frame) const {
  return fd_ >= 0 && queue_.empty() && health_.can_transmit() && frame.id <= CAN_SFF_MASK &&
         frame.length <= CAN_MAX_DLEN;
}

std::size_t SocketCanBus::send_all(Span<const can::Frame> frames) {
  std::size_t refused = 0;
  std::size_t next = 0;
  while (next < frames.size()) {
    // A frame that cannot go at once (refused, or behind a queue) takes send()'s own path.
    if (!can_go_now(frames[next])) {
      if (!is_ok(send(frames[next]))) ++refused;
      ++next;
      continue;
    }
    std::size_t run = 1;
    while (next + run < frames.size() && run < kSendBatchFrames && can_go_now(frames[next + run])) ++run;
    const std::size_t sent = write_batch(Span<const can::Frame>(frames.data() + next, run));
    next += sent;
    if (sent == run) continue;
    // The kernel took the first `sent`; the next one goes by send(), which queues it on a full
    // buffer (the frames after it then queue behind it) or drops it on any other error.
    if (!is_ok(send(frames[next]))) ++refused;
    ++next;
  }
  return refused;
}

std::size_t SocketCanBus::write_batch(Span<const can::Frame> frames) {
  std::array<can_frame, kSendBatchFrames> raw{};
  std::array<iovec, kSendBatchFrames> io{};
  std::array<mmsghdr, kSendBatchFrames> headers{};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    raw[i] = to_raw(frames[i]);
    io[i] = iovec{&raw[i], sizeof(can_frame)};
    headers[i].msg_hdr.msg_iov = &io[i];
    headers[i].msg_hdr.msg_iovlen = 1;
  }
  const int n = ::sendmmsg(fd_, headers.data(), static_cast<unsigned int>(frames.size()), 0);
  if (n <= 0) return 0;
  counters_.frames_sent += static_cast<std::uint32_t>(n);
  return static_cast<std::size_t>(n);
}

std::size_t SocketCanBus::flush() {
  while (fd_ >= 0 && !queue_.empty()) {
    if (!write_now(queue_.front())) {
      if (last_errno_ != ENOBUFS && last_errno_ != EAGAIN && last_errno_ != EWOULDBLOCK) {
        ++counters_.send_errors;
        queue_.pop();
        continue;
      }
      break;
    }
    queue_.pop();
  }
  return queue_.size();
}

}  // namespace dfcov::can_bus
