#include "scenario/obstacle_radii.hpp"

#include <utility>

#include "scenario/field_blame.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

std::optional<ctrl::ObstacleRadii> read_obstacle_radii(const TableView& collision, Diagnostics& diag) {
  const std::size_t errors_before = diag.count();
  ctrl::ObstacleRadii radii;
  FieldOrigins origins;
  store(get_number(collision, "obstacle_safety_m", Need::optional, diag), radii.safety_m, origins,
        "obstacle_safety_m");
  store(get_number(collision, "obstacle_detection_m", Need::optional, diag), radii.detection_m, origins,
        "obstacle_detection_m");
  if (diag.count() != errors_before) return std::nullopt;
  // Each radius on its own first, so that a negative one is not reported as an order problem.
  bool each_ok = true;
  const std::pair<const char*, double> each[] = {{"obstacle_safety_m", radii.safety_m},
                                                 {"obstacle_detection_m", radii.detection_m}};
  for (const auto& [key, value] : each) {
    if (value > 0.0) continue;
    report_field(origins.at(key), "must be > 0", Status::invalid_argument, diag);
    each_ok = false;
  }
  if (each_ok && !is_ok(ctrl::validate(radii))) {
    report_field(origins.at("obstacle_detection_m"),
                 "must be greater than obstacle_safety_m (" + origins.at("obstacle_safety_m").value_text + " m)",
                 Status::invalid_argument, diag);
  }
  if (diag.count() != errors_before) return std::nullopt;
  return radii;
}

}  // namespace dfcov::sim::scenario_read
