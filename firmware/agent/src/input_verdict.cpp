#include "dfcov/agent/input_verdict.hpp"

namespace dfcov::agent {

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::accepted: return "accepted";
    case Verdict::not_finite: return "not_finite";
    case Verdict::own_id: return "own_id";
    case Verdict::unknown_id: return "unknown_id";
    case Verdict::stale: return "stale";
    case Verdict::future: return "future";
    case Verdict::too_old: return "too_old";
    case Verdict::bad_params: return "bad_params";
    case Verdict::table_full: return "table_full";
    case Verdict::out_of_range: return "out_of_range";
    case Verdict::not_ours: return "not_ours";
  }
  return "unknown";
}

std::uint32_t VerdictCounters::rejected() const {
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < kVerdictCount; ++i) {
    const auto v = static_cast<Verdict>(i);
    if (v != Verdict::accepted && v != Verdict::out_of_range) sum += counts_[i];
  }
  return sum;
}

}  // namespace dfcov::agent
