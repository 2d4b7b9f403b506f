#include "scenario/obstacle_motion_table.hpp"

#include "scenario/point_list.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

const std::vector<std::string_view>& motion_keys() {
  static const std::vector<std::string_view> keys = {"velocity_mps", "path_m", "speed_mps"};
  return keys;
}

MotionRead read_obstacle_motion(const TableView& obstacle, Diagnostics& diag) {
  MotionRead out;
  const std::size_t errors_before = diag.count();
  const auto velocity = get_numbers(obstacle, "velocity_mps", 2, Need::optional, diag);
  const Field<std::vector<Vec2>> path = get_points(obstacle, "path_m", 2, Need::optional, diag);
  const Field<double> speed = get_number(obstacle, "speed_mps", Need::optional, diag);
  ObstacleMotion motion;

  if (velocity.present && path.present) {
    diag.error(path.origin.place, path.origin.path + ": an obstacle moves either with velocity_mps or along "
                                                     "path_m, not both");
  } else if (velocity.value) {
    motion.kind = MotionKind::velocity;
    motion.velocity_mps = Vec2((*velocity.value)[0], (*velocity.value)[1]);
    out.speed_origin = velocity.origin;
    out.speed_origin.value_text = format_number(motion.velocity_mps.norm());
    if (motion.velocity_mps.isZero(0.0)) {
      diag.error(velocity.origin.place, velocity.origin.path + ": must not be [0, 0] (omit it for an obstacle "
                                                               "that does not move)");
    }
    if (speed.present) {
      diag.error(speed.origin.place, speed.origin.path + ": only used with path_m (velocity_mps sets the speed)");
    }
  } else if (path.value) {
    motion.kind = MotionKind::path;
    motion.path_m = *path.value;
    if (!speed.present) report_missing(obstacle, "speed_mps", diag, "the speed along path_m");
    if (speed.value && !(*speed.value > 0.0)) {
      diag.error(speed.origin.place, speed.origin.path + ": must be > 0, got " + format_number(*speed.value));
    }
    motion.speed_mps = speed.value.value_or(0.0);
    out.speed_origin = speed.origin;
    out.speed_origin.value_text = format_number(motion.speed_mps);
    if (!(loop_length_m(motion) > 0.0)) {
      diag.error(path.origin.place, path.origin.path + ": its points must not all be the same point");
    }
  } else if (speed.present && !path.present && !velocity.present) {
    diag.error(speed.origin.place, speed.origin.path + ": only used with path_m");
  }
  if (diag.count() == errors_before) out.motion = motion;
  return out;
}

}  // namespace dfcov::sim::scenario_read
