#pragma once
// Turning a controller validate() result into messages that name a field. The controller is
// the one authority on what is valid; this only finds which field it objects to: each field
// is copied alone into a baseline the controller accepts, and the fields it still rejects
// there are reported with a sentence saying what the rule is.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "dfcov/common/status.hpp"
#include "scenario/diagnostics.hpp"
#include "scenario/origin.hpp"

namespace dfcov::sim::scenario_read {

template <typename T>
struct Probe {
  const char* field;                     // key into FieldOrigins
  void (*copy)(const T& from, T& into);  // copies that one field
  const char* rule;                      // "must be > 0": what the controller requires
};

// "agents[3].adf.sigma_m: must be > 0, got -1".
void report_field(const Origin& origin, std::string_view rule, Status status, Diagnostics& diag);

// Returns how many fields were reported (0 when `actual` is valid, or when no field is wrong
// on its own: then only a combination of fields breaks a rule and the caller explains it).
template <typename T, typename Validate>
std::size_t blame_fields(const T& actual, const T& baseline, Validate validate,
                         const std::vector<Probe<T>>& probes, const FieldOrigins& origins,
                         Diagnostics& diag) {
  // A baseline the controller rejects would blame every field; then blame none.
  if (is_ok(validate(actual)) || !is_ok(validate(baseline))) return 0;
  std::size_t blamed = 0;
  for (const Probe<T>& probe : probes) {
    T alone = baseline;
    probe.copy(actual, alone);
    const Status status = validate(alone);
    if (is_ok(status)) continue;
    const auto origin = origins.find(probe.field);
    if (origin == origins.end()) continue;
    report_field(origin->second, probe.rule, status, diag);
    ++blamed;
  }
  return blamed;
}

}  // namespace dfcov::sim::scenario_read
