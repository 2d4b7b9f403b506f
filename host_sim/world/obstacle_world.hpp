#pragma once
// The obstacles of a run as the simulator knows them: every shape at any instant. The sensor
// (proximity_sensor.hpp), the metrics and the pictures all ask it, so they agree.
#include <optional>
#include <vector>

#include "dfcov/common/grid.hpp"
#include "world/obstacle_spec.hpp"

namespace dfcov::sim {

// The nearest obstacle surface over a set of bodies.
struct ObstacleClearance {
  double min_distance_m = 0.0;  // signed (< 0: some body inside an obstacle); +inf with none
  std::int32_t collisions = 0;  // bodies closer than the safety radius (or inside)
};

class ObstacleWorld {
 public:
  ObstacleWorld() = default;
  // `world` is the scenario's rectangle, off which velocity obstacles bounce.
  ObstacleWorld(std::vector<ObstacleSpec> obstacles, const Box& world);

  std::size_t size() const { return obstacles_.size(); }
  const ObstacleSpec& spec(std::size_t i) const { return obstacles_[i]; }
  // How far obstacle i is from where it was written, at t_s.
  Vec2 displacement(std::size_t i, double t_s) const;
  // Obstacle i as it is at t_s (a copy: for pictures, not for inner loops).
  ObstacleShape shape_at(std::size_t i, double t_s) const;

  // Signed distance from q to the nearest surface at t_s; +inf without obstacles.
  double distance_m(const Vec2& q, double t_s) const;
  // Distance along the ray from `origin` at heading `angle_rad` to the first obstacle at t_s,
  // when within max_m.
  std::optional<double> ray_m(const Vec2& origin, double angle_rad, double max_m, double t_s) const;
  // min over bodies of distance_m, and how many are closer than safety_m.
  ObstacleClearance clearance(const std::vector<Vec2>& bodies, double t_s, double safety_m) const;

  bool inside_static(const Vec2& q) const;
  // Per cell (map order): its centre is not inside a static obstacle. Moving obstacles only
  // pass through, so their cells still count.
  std::vector<bool> reachable_cells(const GridSpec& grid) const;

 private:
  std::vector<ObstacleSpec> obstacles_;
  std::vector<Box> boxes_;  // each shape's bounding box as written
  Box world_{};
};

}  // namespace dfcov::sim
