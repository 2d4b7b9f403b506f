#include "scenario/cost_section.hpp"

#include <limits>

#include "scenario/field_blame.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

std::optional<ctrl::CostParams> read_cost(const TableView& cost, Diagnostics& diag) {
  const std::size_t errors_before = diag.count();
  ctrl::CostParams params;
  FieldOrigins origins;
  const Field<std::size_t> error = get_choice(cost, "error", {"absolute", "relative"}, Need::optional, diag);
  if (error.value) params.error_kind = static_cast<ctrl::ErrorKind>(*error.value);
  // c means nothing to the absolute error; a file that sets it most likely forgot the
  // error = "relative" that it was meant for.
  if (params.error_kind == ctrl::ErrorKind::relative) {
    check_keys(cost, {"error", "relative_offset", "penalty_exponent"}, diag);
    store(get_number(cost, "relative_offset", Need::optional, diag), params.relative_offset, origins,
          "relative_offset");
  } else {
    check_keys(cost, {"error", "penalty_exponent"}, diag, {"relative_offset"},
               "used only with error = \"relative\"");
  }
  const Field<std::int64_t> exponent = get_integer(cost, "penalty_exponent", Need::optional, diag);
  if (exponent.value) {
    // Out-of-int32 values become a value the controller surely rejects, not a wrapped one.
    const std::int64_t clamped = std::max<std::int64_t>(
        std::numeric_limits<std::int32_t>::min(),
        std::min<std::int64_t>(*exponent.value, std::numeric_limits<std::int32_t>::max()));
    params.penalty_exponent = static_cast<std::int32_t>(clamped);
  }
  origins["penalty_exponent"] =
      Origin{exponent.origin.path, exponent.origin.place,
             exponent.value ? std::to_string(*exponent.value) : std::to_string(params.penalty_exponent),
             exponent.origin.omitted};

  // A key that failed to read keeps its valid default, so the rest can still be judged.

  using P = Probe<ctrl::CostParams>;
  const std::vector<P> probes = {
      {"penalty_exponent",
       [](const ctrl::CostParams& f, ctrl::CostParams& t) { t.penalty_exponent = f.penalty_exponent; },
       "must be an integer in 2..8"},
      {"relative_offset",
       [](const ctrl::CostParams& f, ctrl::CostParams& t) { t.relative_offset = f.relative_offset; },
       "must be > 0"},
  };
  ctrl::CostParams baseline;
  baseline.error_kind = params.error_kind;
  const auto validate = [](const ctrl::CostParams& c) { return ctrl::validate(c); };
  if (blame_fields(params, baseline, validate, probes, origins, diag) == 0) {
    const Status status = ctrl::validate(params);
    if (!is_ok(status)) {
      diag.error(cost.place(), std::string("cost: the controller rejects these parameters (") +
                                   status_name(status) + ')');
    }
  }
  if (diag.count() != errors_before) return std::nullopt;
  return params;
}

}  // namespace dfcov::sim::scenario_read
