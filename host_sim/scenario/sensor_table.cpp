#include "scenario/sensor_table.hpp"

#include <string>

#include "dfcov/controller/capacity.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

// Stores a number that passed `fits`, else reports `rule` at its key.
template <typename Fits>
void read_number(const TableView& sensor, const char* key, double& target, Fits fits, const char* rule,
                 SensorRead& out, Diagnostics& diag) {
  const Field<double> field = get_number(sensor, key, Need::optional, diag);
  out.ok = out.ok && !(field.present && !field.value);
  if (field.value && !fits(*field.value)) {
    diag.error(field.origin.place, field.origin.path + ": " + rule + ", got " + format_number(*field.value));
    out.ok = false;
  } else if (field.value) {
    target = *field.value;
  }
  Origin origin = field.origin;
  origin.value_text = format_number(target);
  out.origins[key] = origin;
}

}  // namespace

SensorRead read_sensor(const TableView& sensor, Diagnostics& diag) {
  SensorRead out;
  check_keys(sensor, {"beams", "fov_deg", "range_m", "rate_hz", "noise_m", "seed"}, diag);
  SensorSpec& s = out.spec;

  const Field<std::int64_t> beams = get_integer(sensor, "beams", Need::optional, diag);
  out.ok = out.ok && !(beams.present && !beams.value);
  constexpr auto kMaxBeams = static_cast<std::int64_t>(ctrl::kMaxScanBeams);
  if (beams.value && (*beams.value < 1 || *beams.value > kMaxBeams)) {
    diag.error(beams.origin.place, beams.origin.path + ": must be an integer in 1.." + std::to_string(kMaxBeams) +
                                       " (ctrl::kMaxScanBeams), got " + std::to_string(*beams.value));
    out.ok = false;
  } else if (beams.value) {
    s.beams = static_cast<std::int32_t>(*beams.value);
  }
  out.origins["beams"] = beams.origin;

  read_number(sensor, "fov_deg", s.fov_deg, [](double v) { return v > 0.0 && v <= 360.0; },
              "must be in (0, 360] degrees", out, diag);
  read_number(sensor, "range_m", s.range_m, [](double v) { return v > 0.0; }, "must be > 0", out, diag);
  read_number(sensor, "rate_hz", s.rate_hz, [](double v) { return v > 0.0; }, "must be > 0", out, diag);
  read_number(sensor, "noise_m", s.noise_m, [](double v) { return v >= 0.0; }, "must be ≥ 0", out, diag);

  const Field<std::int64_t> seed = get_integer(sensor, "seed", Need::optional, diag);
  out.ok = out.ok && !(seed.present && !seed.value);
  if (seed.value && *seed.value < 0) {
    diag.error(seed.origin.place, seed.origin.path + ": must be an integer ≥ 0, got " + std::to_string(*seed.value));
    out.ok = false;
  } else if (seed.value) {
    s.seed = static_cast<std::uint64_t>(*seed.value);
  }
  return out;
}

}  // namespace dfcov::sim::scenario_read
