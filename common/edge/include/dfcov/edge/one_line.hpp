#pragma once
// Error messages of the file readers (scenario, agent file) are one line each, "FILE:LINE:COL:
// message": tools and tests split them on newlines. A message may quote text from the file
// (a key, or the character the TOML parser saw), and that text can hold any byte, so control
// characters are written as escapes. Edge code only (it allocates): never in the controller.
#include <cstdio>
#include <string>
#include <string_view>

namespace dfcov::edge {

inline std::string one_line(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7F) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned>(byte));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace dfcov::edge
