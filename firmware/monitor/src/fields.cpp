#include "dfcov/monitor/fields.hpp"

#include <cmath>
#include <cstdio>

namespace dfcov::monitor {

std::string right_field(const std::string& text, int width) {
  const std::size_t w = width > 0 ? static_cast<std::size_t>(width) : 0;
  return " " + (text.size() < w ? std::string(w - text.size(), ' ') + text : text);
}

std::string text_field(const std::string& text, int width) {
  const std::size_t w = width > 0 ? static_cast<std::size_t>(width) : 0;
  return " " + (text.size() < w ? text + std::string(w - text.size(), ' ') : text);
}

std::string number_field(double value, int width, int decimals) {
  if (std::isnan(value)) return right_field("-", width);
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  // Exponent form, with as many digits as the column allows (at least one).
  for (int digits = decimals; std::string(text).size() > static_cast<std::size_t>(width) && digits >= 0; --digits) {
    std::snprintf(text, sizeof text, "%.*e", digits, value);
  }
  return right_field(text, width);
}

std::string general_field(double value, int width, int significant) {
  if (std::isnan(value)) return right_field("-", width);
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", significant, value);
  return right_field(text, width);
}

std::string count_field(std::uint64_t count, int width) { return right_field(std::to_string(count), width); }

}  // namespace dfcov::monitor
