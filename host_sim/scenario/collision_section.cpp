#include "scenario/collision_section.hpp"

#include <limits>

#include "scenario/field_blame.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

std::optional<ctrl::CollisionRadii> read_collision(const TableView& collision, Diagnostics& diag) {
  const std::size_t errors_before = diag.count();
  // The obstacle radii share the table; obstacle_radii.cpp reads them.
  check_keys(collision, {"safety_m", "detection_m", "obstacle_safety_m", "obstacle_detection_m"}, diag);
  ctrl::CollisionRadii radii;
  FieldOrigins origins;
  store(get_number(collision, "safety_m", Need::optional, diag), radii.safety_m, origins, "safety_m");
  store(get_number(collision, "detection_m", Need::optional, diag), radii.detection_m, origins,
        "detection_m");
  // A radius that failed to read keeps its default: the other is still judged alone, but
  // not their order, which would compare it with a number the user did not write.
  const bool both_read = diag.count() == errors_before;

  // A baseline with a tiny r and a huge R, so each radius alone is judged on its own range
  // and only their order (R > r) is left for the combined message.
  ctrl::CollisionRadii baseline;
  baseline.safety_m = std::numeric_limits<double>::min();
  baseline.detection_m = std::numeric_limits<double>::max();
  using P = Probe<ctrl::CollisionRadii>;
  const std::vector<P> probes = {
      {"safety_m", [](const ctrl::CollisionRadii& f, ctrl::CollisionRadii& t) { t.safety_m = f.safety_m; },
       "must be > 0"},
      {"detection_m",
       [](const ctrl::CollisionRadii& f, ctrl::CollisionRadii& t) { t.detection_m = f.detection_m; },
       "must be > 0"},
  };
  const auto validate = [](const ctrl::CollisionRadii& r) { return ctrl::validate(r); };
  if (blame_fields(radii, baseline, validate, probes, origins, diag) == 0 && both_read &&
      !is_ok(ctrl::validate(radii))) {
    report_field(origins.at("detection_m"),
                 "must be greater than safety_m (" + origins.at("safety_m").value_text + " m)",
                 Status::invalid_argument, diag);
  }
  if (diag.count() != errors_before) return std::nullopt;
  return radii;
}

}  // namespace dfcov::sim::scenario_read
