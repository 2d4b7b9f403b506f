#pragma once
// The scenario's obstacles on a map picture.
#include "output/plot.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

// Static obstacles solid, moving ones where they are at t_s.
void add_obstacle_areas(const Scenario& scenario, double t_s, MapPicture& picture);

}  // namespace dfcov::sim
