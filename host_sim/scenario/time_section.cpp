#include "scenario/time_section.hpp"

#include <limits>

#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

std::optional<double> positive(const Field<double>& field, Diagnostics& diag) {
  if (!field.value) return std::nullopt;
  if (*field.value > 0.0) return field.value;
  diag.error(field.origin.place,
             field.origin.path + ": must be > 0, got " + format_number(*field.value));
  return std::nullopt;
}

}  // namespace

TimeRead read_time(const TableView& time, Diagnostics& diag) {
  check_keys(time, {"duration_s", "period_s", "log_every_steps"}, diag);
  TimeRead out;
  out.duration_s = positive(get_number(time, "duration_s", Need::required, diag), diag);
  // period_s is also checked by ctrl::validate(AgentConfig); checking it here reports it once
  // at [time] instead of once per agent.
  out.period_s = positive(get_number(time, "period_s", Need::required, diag), diag);
  const Field<std::int64_t> every = get_integer(time, "log_every_steps", Need::optional, diag);
  if (!every.present) {
    out.log_every_steps = 1;
  } else if (every.value) {
    if (*every.value >= 1 && *every.value <= std::numeric_limits<std::int32_t>::max()) {
      out.log_every_steps = static_cast<std::int32_t>(*every.value);
    } else {
      diag.error(every.origin.place, every.origin.path + ": must be an integer ≥ 1, got " +
                                         std::to_string(*every.value));
    }
  }
  return out;
}

}  // namespace dfcov::sim::scenario_read
