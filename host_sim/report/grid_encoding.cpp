#include "report/grid_encoding.hpp"

#include <cmath>
#include <limits>

namespace dfcov::sim {

namespace {
constexpr unsigned char kNoValue = 255;
constexpr double kTopLevel = 254.0;
}  // namespace

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t k = 0; k < bytes.size(); k += 3) {
    const unsigned a = bytes[k];
    const unsigned b = k + 1 < bytes.size() ? bytes[k + 1] : 0u;
    const unsigned c = k + 2 < bytes.size() ? bytes[k + 2] : 0u;
    const unsigned triple = (a << 16U) | (b << 8U) | c;
    out.push_back(kAlphabet[(triple >> 18U) & 63U]);
    out.push_back(kAlphabet[(triple >> 12U) & 63U]);
    out.push_back(k + 1 < bytes.size() ? kAlphabet[(triple >> 6U) & 63U] : '=');
    out.push_back(k + 2 < bytes.size() ? kAlphabet[triple & 63U] : '=');
  }
  return out;
}

nlohmann::json encode_grid(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::fmin(lo, v);
    hi = std::fmax(hi, v);
  }
  if (!(lo <= hi)) lo = hi = 0.0;  // no finite cell at all
  const double span = hi - lo;
  std::vector<unsigned char> bytes;
  bytes.reserve(values.size());
  for (const double v : values) {
    if (!std::isfinite(v)) {
      bytes.push_back(kNoValue);
    } else {
      bytes.push_back(static_cast<unsigned char>(span > 0.0 ? std::lround(kTopLevel * (v - lo) / span) : 0));
    }
  }
  return {{"min", lo}, {"max", hi}, {"bytes", base64(bytes)}};
}

}  // namespace dfcov::sim
