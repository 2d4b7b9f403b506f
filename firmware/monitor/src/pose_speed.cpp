#include "dfcov/monitor/pose_speed.hpp"

#include <cmath>
#include <limits>

namespace dfcov::monitor {

double speed_mps(const PoseSample& earlier, const PoseSample& later) {
  const double dt_s = later.time_s - earlier.time_s;
  const double distance_m = std::hypot(later.x_m - earlier.x_m, later.y_m - earlier.y_m);
  if (!std::isfinite(dt_s) || !(dt_s > 0.0) || !std::isfinite(distance_m)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return distance_m / dt_s;
}

}  // namespace dfcov::monitor
