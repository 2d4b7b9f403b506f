#include "scenario/comms_section.hpp"

#include <limits>
#include <string>

#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

void report(const Field<double>& field, const char* rule, Diagnostics& diag) {
  diag.error(field.origin.place,
             field.origin.path + ": " + rule + ", got " + format_number(*field.value));
}

void report(const Field<std::int64_t>& field, const char* rule, Diagnostics& diag) {
  diag.error(field.origin.place,
             field.origin.path + ": " + rule + ", got " + std::to_string(*field.value));
}

}  // namespace

std::optional<CommsSpec> read_comms(const TableView& comms, Diagnostics& diag) {
  const std::size_t errors_before = diag.count();
  check_keys(comms, {"range_m", "delay_s", "loss_probability", "seed", "tiles_per_tick"}, diag);
  CommsSpec spec;

  // The simulator reads range_m = 0 as "unlimited"; in the file that is said by omitting the
  // key, so a written 0 (most likely a mistake) is rejected.
  const Field<double> range = get_number(comms, "range_m", Need::optional, diag);
  if (range.value) {
    if (*range.value > 0.0) {
      spec.range_m = *range.value;
    } else {
      report(range, "must be > 0 (omit it for an unlimited range)", diag);
    }
  }

  const Field<double> delay = get_number(comms, "delay_s", Need::optional, diag);
  if (delay.value) {
    if (*delay.value >= 0.0) {
      spec.delay_s = *delay.value;
    } else {
      report(delay, "must be ≥ 0", diag);
    }
  }

  const Field<double> loss = get_number(comms, "loss_probability", Need::optional, diag);
  if (loss.value) {
    if (*loss.value >= 0.0 && *loss.value < 1.0) {
      spec.loss_probability = *loss.value;
    } else {
      report(loss, "must be in [0, 1) (1 would lose every message)", diag);
    }
  }

  const Field<std::int64_t> seed = get_integer(comms, "seed", Need::optional, diag);
  if (seed.value) {
    if (*seed.value >= 0) {
      spec.seed = static_cast<std::uint64_t>(*seed.value);
    } else {
      report(seed, "must be an integer ≥ 0", diag);
    }
  }

  const Field<std::int64_t> tiles = get_integer(comms, "tiles_per_tick", Need::optional, diag);
  if (tiles.value) {
    if (*tiles.value >= 0 && *tiles.value <= std::numeric_limits<std::int32_t>::max()) {
      spec.tiles_per_tick = static_cast<std::int32_t>(*tiles.value);
    } else {
      report(tiles, "must be an integer ≥ 0", diag);
    }
  }

  if (diag.count() != errors_before) return std::nullopt;
  return spec;
}

}  // namespace dfcov::sim::scenario_read
