#pragma once
// systemd's service notification protocol (sd_notify), for a robot process run by a unit with
// Type=notify and WatchdogSec= (deploy/systemd/dfagent@.service, docs/deployment.md): tell the
// service manager when set-up is done (READY=1), that the control loop is alive (WATCHDOG=1) and
// that an orderly stop has begun (STOPPING=1).
//
// Written here instead of using libsystemd's sd_notify(): that one opens a socket and sends with
// a blocking sendmsg() on every call, and its watchdog call may allocate. Ours opens the socket
// once at set-up and sends every datagram with MSG_DONTWAIT | MSG_NOSIGNAL from a fixed buffer,
// so the control loop can never block, allocate or take a SIGPIPE for the service manager's
// sake. A datagram that the manager's queue cannot take now is reported as a failed call and
// the next ping tries again. Edge code: Linux calls.
#include <sys/socket.h>
#include <sys/un.h>

#include <cstddef>
#include <cstdint>

namespace dfcov::runtime {

class ServiceNotifier {
 public:
  // Set-up phase (opens the socket): $NOTIFY_SOCKET, a path or,
  // starting with '@', a name in the abstract namespace; $WATCHDOG_USEC and $WATCHDOG_PID as
  // systemd sets them. Without NOTIFY_SOCKET (not run by systemd, or not Type=notify) the
  // notifier is disabled: every call is a no-op returning false.
  static ServiceNotifier from_environment();

  ServiceNotifier() = default;
  ~ServiceNotifier();
  ServiceNotifier(ServiceNotifier&& other) noexcept;
  ServiceNotifier& operator=(ServiceNotifier&& other) noexcept;
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;

  // A socket is open and a destination known.
  bool enabled() const { return fd_ >= 0; }

  // Each sends one datagram; true when the whole datagram was queued. Never blocks.
  bool ready();      // "READY=1": set-up is done, the unit is started
  bool stopping();   // "STOPPING=1": an orderly stop has begun
  bool watchdog();   // "WATCHDOG=1": the loop is alive; call at half watchdog_period_ns() or faster
  // "STATUS=<text>": one line shown by `systemctl status`. Texts longer than the fixed buffer
  // (kMaxStatus_bytes) or containing a newline are refused (false), not cut.
  bool status(const char* text);

  // The service's watchdog period from WATCHDOG_USEC, in ns; 0 = no watchdog (unset, not a
  // positive number, or WATCHDOG_PID names another process: the watchdog is not ours to feed).
  std::int64_t watchdog_period_ns() const { return watchdog_period_ns_; }

  static constexpr std::size_t kMaxStatus_bytes = 200;

 private:
  bool send(const char* message, std::size_t length);

  int fd_ = -1;
  sockaddr_un address_{};
  socklen_t address_length_ = 0;
  std::int64_t watchdog_period_ns_ = 0;
};

}  // namespace dfcov::runtime
