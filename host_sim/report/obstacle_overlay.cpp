#include "report/obstacle_overlay.hpp"

#include "world/obstacle_world.hpp"

namespace dfcov::sim {

void add_obstacle_areas(const Scenario& scenario, double t_s, MapPicture& picture) {
  const ObstacleWorld world(scenario.obstacles, scenario.grid.bounds());
  for (std::size_t i = 0; i < world.size(); ++i) {
    picture.areas.push_back({outline(world.shape_at(i, t_s)), !world.spec(i).is_static()});
  }
}

}  // namespace dfcov::sim
