#pragma once
// [time]: how long the run lasts, the controller period (= simulation step), logging rate.
#include <cstdint>
#include <optional>

#include "scenario/diagnostics.hpp"
#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

// Each value is set only when it was read and is valid, so later sections can still check
// what depends on the valid ones.
struct TimeRead {
  std::optional<double> duration_s;
  std::optional<double> period_s;
  std::optional<std::int32_t> log_every_steps;
};

TimeRead read_time(const TableView& time, Diagnostics& diag);

}  // namespace dfcov::sim::scenario_read
