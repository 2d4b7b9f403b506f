#include "launcher/console_reader.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dfcov::launcher {

namespace {
// One read per call: a file redirected to stdin is always readable, and its lines are taken a
// chunk per loop turn rather than all at once.
constexpr std::size_t kReadChunkBytes = 4096;
}  // namespace

std::string ConsoleReader::read_lines(std::vector<ConsoleLine>& lines, double now_s) {
  if (ended_ || now_s < retry_at_s_) return {};
  pollfd p{fd_, POLLIN, 0};
  const int ready = poll(&p, 1, 0);
  if (ready < 0) return {};  // EINTR: next turn
  if (ready == 0) return {};
  if ((p.revents & POLLNVAL) != 0) {
    ended_ = true;
    return "standard input is not open: no operator commands (SIGUSR1 still e-stops every robot)";
  }
  char buffer[kReadChunkBytes];
  const ssize_t n = read(fd_, buffer, sizeof buffer);
  if (n > 0) {
    said_not_readable_ = false;
    take(buffer, static_cast<std::size_t>(n), lines);
    return {};
  }
  if (n < 0 && (errno == EINTR || errno == EAGAIN)) return {};
  if (n < 0 && errno == EIO) {  // a background job reading its terminal
    retry_at_s_ = now_s + kRetryNotReadable_s;
    if (said_not_readable_) return {};
    said_not_readable_ = true;
    return "standard input (a terminal) is not readable in the background: commands are read once dflaunch is in "
           "the foreground";
  }
  if (!partial_.empty() || discarding_) end_line(lines);
  ended_ = true;
  if (n < 0)
    return std::string("standard input unreadable (") + std::strerror(errno) +
           "): no more operator commands (SIGUSR1 still e-stops every robot)";
  return "standard input closed: no more operator commands (SIGUSR1 still e-stops every robot)";
}

void ConsoleReader::take(const char* bytes, std::size_t count, std::vector<ConsoleLine>& lines) {
  for (std::size_t i = 0; i < count; ++i) {
    if (bytes[i] == '\n') {
      end_line(lines);
      continue;
    }
    if (discarding_) continue;
    if (partial_.size() >= kMaxLineBytes) {
      discarding_ = true;
      partial_.clear();
      continue;
    }
    partial_ += bytes[i];
  }
}

void ConsoleReader::end_line(std::vector<ConsoleLine>& lines) {
  ConsoleLine line;
  line.too_long = discarding_;
  if (!discarding_) line.text = partial_;
  lines.push_back(line);
  partial_.clear();
  discarding_ = false;
}

}  // namespace dfcov::launcher
