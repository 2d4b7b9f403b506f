#include "dfcov/runtime/service_notify.hpp"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace dfcov::runtime {

namespace {

constexpr char kReady[] = "READY=1";
constexpr char kStopping[] = "STOPPING=1";
constexpr char kWatchdog[] = "WATCHDOG=1";
constexpr char kStatusPrefix[] = "STATUS=";

// A decimal integer > 0 filling the whole text; 0 for anything else (empty, sign, junk,
// overflow). systemd writes plain digits.
long long positive_decimal(const char* text) {
  if (text == nullptr || *text < '0' || *text > '9') return 0;
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value <= 0) return 0;
  return value;
}

// WATCHDOG_USEC in ns, honouring WATCHDOG_PID as sd_watchdog_enabled() does: a watchdog meant
// for another process (a wrapper's child, or the parent that forked us) is not ours.
std::int64_t watchdog_from_environment() {
  const long long usec = positive_decimal(std::getenv("WATCHDOG_USEC"));
  if (usec == 0) return 0;
  if (const char* pid_text = std::getenv("WATCHDOG_PID")) {
    if (positive_decimal(pid_text) != static_cast<long long>(getpid())) return 0;
  }
  constexpr long long kMaxUsec = INT64_MAX / 1000;
  return usec > kMaxUsec ? 0 : static_cast<std::int64_t>(usec) * 1000;
}

}  // namespace

ServiceNotifier ServiceNotifier::from_environment() {
  ServiceNotifier n;
  n.watchdog_period_ns_ = watchdog_from_environment();
  const char* socket_name = std::getenv("NOTIFY_SOCKET");
  if (socket_name == nullptr) return n;
  // Only the two forms of AF_UNIX: a path, or '@' for the abstract namespace (newer systemd also
  // knows vsock: addresses, for virtual machines; a robot board is not one).
  const std::size_t length = std::strlen(socket_name);
  if (length < 2 || (socket_name[0] != '/' && socket_name[0] != '@') || length > sizeof n.address_.sun_path) {
    return n;
  }
  n.address_.sun_family = AF_UNIX;
  std::memcpy(n.address_.sun_path, socket_name, length);
  const bool abstract = socket_name[0] == '@';
  if (abstract) {
    // The abstract name is exactly these bytes with a leading NUL: no terminator counted.
    n.address_.sun_path[0] = '\0';
    n.address_length_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + length);
  } else {
    if (length == sizeof n.address_.sun_path) return n;  // no room for the terminator
    n.address_length_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + length + 1);
  }
  // Not connected: every datagram is addressed (sendto), so a service manager that re-executes
  // itself (daemon-reexec binds the socket anew at the same name) is still reached.
  n.fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  return n;
}

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0) (void)close(fd_);
}

ServiceNotifier::ServiceNotifier(ServiceNotifier&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      address_(other.address_),
      address_length_(other.address_length_),
      watchdog_period_ns_(other.watchdog_period_ns_) {}

ServiceNotifier& ServiceNotifier::operator=(ServiceNotifier&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) (void)close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    address_ = other.address_;
    address_length_ = other.address_length_;
    watchdog_period_ns_ = other.watchdog_period_ns_;
  }
  return *this;
}

bool ServiceNotifier::send(const char* message, std::size_t length) {
  if (fd_ < 0) return false;
  // MSG_DONTWAIT: a full receive queue at the manager fails this ping (EAGAIN) instead of
  // stalling the loop; MSG_NOSIGNAL: no SIGPIPE, whatever the peer's state.
  const ssize_t sent = sendto(fd_, message, length, MSG_DONTWAIT | MSG_NOSIGNAL,
                              reinterpret_cast<const sockaddr*>(&address_), address_length_);
  return sent == static_cast<ssize_t>(length);
}

bool ServiceNotifier::ready() { return send(kReady, sizeof kReady - 1); }
bool ServiceNotifier::stopping() { return send(kStopping, sizeof kStopping - 1); }
bool ServiceNotifier::watchdog() { return send(kWatchdog, sizeof kWatchdog - 1); }

bool ServiceNotifier::status(const char* text) {
  if (fd_ < 0 || text == nullptr) return false;
  const std::size_t length = strnlen(text, kMaxStatus_bytes + 1);
  if (length > kMaxStatus_bytes || std::memchr(text, '\n', length) != nullptr) return false;
  std::array<char, sizeof kStatusPrefix - 1 + kMaxStatus_bytes> buffer;
  std::memcpy(buffer.data(), kStatusPrefix, sizeof kStatusPrefix - 1);
  std::memcpy(buffer.data() + sizeof kStatusPrefix - 1, text, length);
  return send(buffer.data(), sizeof kStatusPrefix - 1 + length);
}

}  // namespace dfcov::runtime
