#include "scenario/obstacle_checks.hpp"

#include <limits>
#include <string>

#include "scenario/field_blame.hpp"
#include "scenario/sensor_table.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

std::string obstacle_name(const ObstaclesRead& obstacles, std::size_t k) {
  return index_path("obstacles", obstacles.indices[k]) + " (line " + std::to_string(obstacles.lines[k]) + ')';
}

void check_start(const TableView& agent, const ObstaclesRead& obstacles, const ctrl::ObstacleRadii& radii,
                 Diagnostics& diag) {
  // Read again, quietly: a start that is wrong has been reported by read_agents already.
  Diagnostics quiet(diag.scenario_file());
  const Field<std::vector<double>> start = get_numbers(agent, "start", 3, Need::optional, quiet);
  if (!start.value) return;
  const Vec2 q((*start.value)[0], (*start.value)[1]);
  std::size_t nearest = 0;
  double nearest_m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < obstacles.obstacles.size(); ++k) {
    const double d = signed_distance_m(obstacles.obstacles[k].shape, q);
    if (d < nearest_m) {
      nearest_m = d;
      nearest = k;
    }
  }
  if (nearest_m > radii.safety_m) return;
  const std::string where = start.origin.path + ": (" + format_number(q.x()) + ", " + format_number(q.y()) + ") is ";
  if (nearest_m <= 0.0) {
    diag.error(start.origin.place, where + "inside " + obstacle_name(obstacles, nearest));
    return;
  }
  diag.error(start.origin.place, where + format_number(nearest_m) + " m from " + obstacle_name(obstacles, nearest) +
                                     "; an agent must start more than collision.obstacle_safety_m = " +
                                     format_number(radii.safety_m) + " m from every obstacle");
}

void check_sensor(const TableView& agent, const AgentSpec& spec, const ObstacleCheckContext& context,
                  Diagnostics& diag) {
  Diagnostics quiet(diag.scenario_file());
  const SensorRead sensor = read_sensor(agent.sub("sensor", quiet), quiet);
  if (!sensor.ok || quiet.count() != 0) return;  // reported when the agents were read
  const SensorSpec& s = sensor.spec;
  const double big_r = context.radii->detection_m;
  if (s.range_m < big_r) {
    report_field(sensor.origins.at("range_m"),
                 "must be ≥ collision.obstacle_detection_m = " + format_number(big_r) +
                     " m: the obstacle barrier acts that far, so the sensor must see that far",
                 Status::invalid_argument, diag);
    return;
  }
  if (!context.period_s) return;
  const double period = *context.period_s;
  if (s.rate_hz * period > 1.0 + 1e-9) {
    report_field(sensor.origins.at("rate_hz"),
                 "must be ≤ 1/time.period_s = " + format_number(1.0 / period) + " Hz (one scan a control period at most)",
                 Status::invalid_argument, diag);
    return;
  }
  // A point beyond the range at one scan is unknown until the next is acted on, a scan
  // interval and a period later; by then it must still be outside R_o, or the guard would not
  // know a body it has to keep clear of.
  const double closing_m =
      (spec.config.limits.max_speed_mps + context.obstacles->speed_bound_mps) * (1.0 / s.rate_hz + period);
  const double needed_m = big_r + closing_m;
  if (s.range_m + 1e-12 >= needed_m) return;
  report_field(sensor.origins.at("range_m"),
               "must be ≥ collision.obstacle_detection_m + (limits.max_speed_mps + the obstacles' speed bound)·"
               "(1/rate_hz + time.period_s) = " +
                   format_number(big_r) + " + " + format_number(closing_m) + " = " + format_number(needed_m) +
                   " m, so that an obstacle is seen before it is within obstacle_detection_m",
               Status::invalid_argument, diag);
}

}  // namespace

void check_agents_among_obstacles(const TableView& root, const ObstacleCheckContext& context, Diagnostics& diag) {
  if (context.obstacles == nullptr || context.obstacles->obstacles.empty() || !context.radii ||
      context.agents == nullptr) {
    return;
  }
  const TableView::Found found = root.find("agents");
  const toml::array* list = found.node != nullptr ? found.node->as_array() : nullptr;
  if (list == nullptr || list->size() != context.agents->size()) return;  // some entry was not a table
  Diagnostics quiet(diag.scenario_file());
  const TableView defaults = root.sub("defaults", quiet);
  for (std::size_t i = 0; i < list->size(); ++i) {
    const toml::table* table = list->get(i)->as_table();
    if (table == nullptr) return;
    TableView agent(*table, index_path("agents", i));
    agent.add_fallback(defaults);
    check_start(agent, *context.obstacles, *context.radii, diag);
    check_sensor(agent, (*context.agents)[i], context, diag);
  }
}

}  // namespace dfcov::sim::scenario_read
