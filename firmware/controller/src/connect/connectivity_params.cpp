#include "dfcov/controller/connect/connectivity_params.hpp"

#include <cmath>

namespace dfcov::ctrl {

Status validate(const ConnectivityParams& params) {
  for (const ConnectivityRealField& field : kConnectivityRealFields) {
    const double value = params.*field.member;
    if (!std::isfinite(value)) return Status::not_finite;
    const bool below = field.min_open ? !(value > field.min) : !(value >= field.min);
    if (below || value > field.max) return Status::invalid_argument;
  }
  if (params.k1 >= params.k3) return Status::invalid_argument;
  if (params.rounds_per_period < 1 || params.rounds_per_period > kMaxConsensusRounds) {
    return Status::invalid_argument;
  }
  if (params.enabled && params.team_size < 2) return Status::invalid_argument;
  return Status::ok;
}

namespace {
// The library links nothing of libc but libm and mem*: no strcmp (tests/unit/check_symbols.sh).
bool same_text(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}
}  // namespace

const ConnectivityRealField* find_connectivity_field(const char* key) {
  if (key == nullptr) return nullptr;
  for (const ConnectivityRealField& field : kConnectivityRealFields) {
    if (same_text(field.key, key)) return &field;
  }
  return nullptr;
}

}  // namespace dfcov::ctrl
