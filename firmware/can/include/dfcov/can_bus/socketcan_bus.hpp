#pragma once
// A SocketCAN CAN_RAW socket bound to one interface, used without ever blocking: the control
// loop drains what has arrived and sends what it must, then goes on. Kernel filters pass only
// the frames of the drive nodes this robot owns (and error frames), so another robot's traffic
// on a shared bus costs nothing here.
#include <linux/can.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/can_bus/bus_health.hpp"
#include "dfcov/can_bus/tx_queue.hpp"
#include "dfcov/common/can/odrive_can_simple.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::can_bus {

inline constexpr std::size_t kMaxFilteredNodes = 16;
// Bounds one receive(): error frames and frames we never use are consumed on the way to a data
// frame, at most this many per call (then it answers nothing), so a flood of them cannot hold
// the loop either.
inline constexpr std::size_t kMaxSkippedPerReceive = 64;
// Frames asked of the kernel in one system call: a robot's drives send a few per axis and period.
inline constexpr std::size_t kReceiveBatchFrames = 16;
inline constexpr std::size_t kSendBatchFrames = 16;
// A receive time stamp and the kernel's drop count, as ancillary data of one frame.
inline constexpr std::size_t kReceiveControlBytes = CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t));

// A received data frame and how old it was when read, from the kernel's receive time stamp.
struct ReceivedFrame {
  can::Frame frame;
  double age_s = 0.0;
};

struct BusCounters {
  std::uint32_t frames_received = 0;
  std::uint32_t frames_sent = 0;
  std::uint32_t frames_queued = 0;    // the kernel said ENOBUFS/EAGAIN: kept for later
  std::uint32_t frames_rejected = 0;  // remote, extended-id or over-long frames we never use
  std::uint32_t send_errors = 0;      // any other write error (the frame is dropped)
  std::uint32_t receive_errors = 0;
  // Frames the kernel dropped because this socket's receive buffer was full (SO_RXQ_OVFL, as of
  // the last frame read): what a loop that reads a bounded number per period leaves behind
  // under a flood.
  std::uint32_t frames_dropped_by_kernel = 0;
  std::uint32_t skip_limit_hits = 0;  // receive() calls that stopped at kMaxSkippedPerReceive
};

enum class ReceiveOutcome : std::uint8_t { frame, nothing, error };

class SocketCanBus {
 public:
  SocketCanBus() = default;
  ~SocketCanBus();
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Opens and binds the socket. `node_ids` empty: receive every standard frame (the
  // simulator's drives use this to hear all commands; a robot passes its own drives).
  // Fails with invalid_argument for an unknown interface and not_configured when the kernel
  // has no CAN (EAFNOSUPPORT); `last_errno()` tells more.
  Status open(const char* interface_name, Span<const std::uint8_t> node_ids);
  void close();
  bool is_open() const { return fd_ >= 0; }

  // Reads at most one frame; never blocks. Error frames are consumed into health() and do not
  // come out as frames (the call goes on to the next one, at most kMaxSkippedPerReceive times).
  // The kernel is asked for up to kReceiveBatchFrames frames at once (one recvmmsg): under
  // user-mode Linux every system call costs ~30 µs, and a period's frames come in bursts.
  ReceiveOutcome receive(ReceivedFrame& out);

  // true (default): ReceivedFrame::age_s is measured from the kernel's time stamp, which costs
  // one clock read per frame. false: age_s stays 0, for users on a simulated clock (lockstep),
  // where wall-clock ages mean nothing and, under user-mode Linux, each clock read is a system call.
  void measure_ages(bool measure) { measure_ages_ = measure; }
  // Ages are measured against one clock read per burst of frames — re-read only for a frame
  // stamped after it, and forgotten when receive() answers nothing or on this call — so a
  // backlog costs one system call a frame, not two (under user-mode Linux each is ~30 µs or
  // more). A reader that stops at a frame limit calls this before its next burst, else the
  // frames it left would be aged against the old read.
  void forget_clock() { clock_valid_ = false; }

  // Sends now or queues (newest frame per id wins). Never blocks. A bus-off controller takes
  // nothing: the frame is dropped and Status::not_configured returned.
  Status send(const can::Frame& frame);
  // send() for each frame, in order, with the frames that can go at once handed to the kernel
  // together (one sendmmsg per kSendBatchFrames). Returns how many send() would have refused.
  std::size_t send_all(Span<const can::Frame> frames);
  // Retries the queue; call once per loop. Returns how many frames are still waiting.
  std::size_t flush();

  // Drops everything queued (after bus-off, queued set-points are stale by definition).
  void discard_queue() { queue_.clear(); }

  const BusHealth& health() const { return health_; }
  BusHealth& health() { return health_; }
  const BusCounters& counters() const { return counters_; }
  const TxQueue& queue() const { return queue_; }
  int last_errno() const { return last_errno_; }
  int fd() const { return fd_; }

 private:
  bool write_now(const can::Frame& frame);
  bool can_go_now(const can::Frame& frame) const;
  std::size_t write_batch(Span<const can::Frame> frames);
  ReceiveOutcome refill();

  // The frames of the last recvmmsg not yet handed out, each with its own ancillary data.
  struct ReceiveBatch {
    std::array<can_frame, kReceiveBatchFrames> frames{};
    std::array<iovec, kReceiveBatchFrames> io{};
    std::array<mmsghdr, kReceiveBatchFrames> headers{};
    alignas(cmsghdr) std::array<std::array<char, kReceiveControlBytes>, kReceiveBatchFrames> control{};
    std::size_t count = 0;
    std::size_t next = 0;
  };

  int fd_ = -1;
  int last_errno_ = 0;
  bool measure_ages_ = true;
  bool clock_valid_ = false;
  double clock_s_ = 0.0;  // CLOCK_REALTIME at the last read of this burst
  BusHealth health_{};
  TxQueue queue_{};
  BusCounters counters_{};
  ReceiveBatch received_{};
};

}  // namespace dfcov::can_bus
