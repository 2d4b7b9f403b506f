#pragma once
// The operator's lines from a file descriptor (dflaunch's standard input), read without ever
// waiting: poll() with no timeout, then one read() of what is there, so the launcher's loop
// (missions, retasks, e-stops) goes on whether anyone types or not. The descriptor's flags are
// not touched: O_NONBLOCK on a terminal would be left on for the shell after dflaunch exits.
//
// End of input (a closed pipe, /dev/null, a file read to its end, Ctrl-D) ends the reading for
// good: the descriptor is not polled again, so it can not spin. A terminal that dflaunch may
// not read (a background job: EIO, SIGTTIN being ignored) is tried again a second later.
#include <cstddef>
#include <string>
#include <vector>

namespace dfcov::launcher {

struct ConsoleLine {
  std::string text;       // without its newline; empty when too_long
  bool too_long = false;  // longer than kMaxLineBytes: dropped whole, up to its newline
};

class ConsoleReader {
 public:
  // No command is near this long; a longer line is noise (or a paste gone wrong).
  static constexpr std::size_t kMaxLineBytes = 200;
  static constexpr double kRetryNotReadable_s = 1.0;

  explicit ConsoleReader(int fd) : fd_(fd) {}

  // Appends the complete lines waiting (a last line without newline counts once the input
  // ended). now_s: steady seconds, for the retry of a terminal not readable. Returns a note for
  // the operator when the state of the input changed (ended, not readable), else empty.
  std::string read_lines(std::vector<ConsoleLine>& lines, double now_s);

  bool ended() const { return ended_; }

 private:
  void take(const char* bytes, std::size_t count, std::vector<ConsoleLine>& lines);
  void end_line(std::vector<ConsoleLine>& lines);

  int fd_;
  bool ended_ = false;
  bool said_not_readable_ = false;
  double retry_at_s_ = 0.0;
  std::string partial_;
  bool discarding_ = false;  // inside a line found too long
};

}  // namespace dfcov::launcher
