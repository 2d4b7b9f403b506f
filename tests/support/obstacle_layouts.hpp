#pragma once
// Random obstacle layouts and starts for the campaigns (in-process and process mode): the
// effective-coverage experiment with four random static obstacles (circles or turned
// rectangles) and two random moving circles (speed bound 0.5 m/s), and the five agents at
// random starts at least 3 m apart. Whether a start is too near an obstacle is the scenario
// loader's to say; a refused layout is simply drawn again. Include after dfcov_test.hpp (Rng).
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dfcov/common/geometry.hpp"

namespace dfcov::test {

// The text of a scenario file (for a base layout), or empty when it cannot be read.
inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return in ? text.str() : std::string();
}

// Replaces the [[obstacles]] entries and the agents' starts of the base scenario.
inline std::string random_layout(const std::string& base, Rng& rng, double duration_s) {
  std::string s = base;
  const std::size_t first = s.find("[[obstacles]]");
  const std::size_t output = s.find("[output]");
  std::ostringstream obstacles;
  obstacles.precision(10);
  obstacles << "[obstacles_defaults]\nspeed_bound_mps = 0.5\n\n";
  for (int k = 0; k < 4; ++k) {
    const double x = rng.uniform(15.0, 85.0);
    const double y = rng.uniform(15.0, 85.0);
    if (rng.chance(0.5)) {
      obstacles << "[[obstacles]]\nkind = \"circle\"\ncenter_m = [" << x << ", " << y << "]\nradius_m = "
                << rng.uniform(1.0, 6.0) << "\n\n";
    } else {
      obstacles << "[[obstacles]]\nkind = \"rectangle\"\nmin_m = [" << x << ", " << y << "]\nmax_m = ["
                << x + rng.uniform(1.0, 12.0) << ", " << y + rng.uniform(1.0, 6.0) << "]\nangle_deg = "
                << rng.uniform(0.0, 90.0) << "\n\n";
    }
  }
  for (int k = 0; k < 2; ++k) {
    const double heading = rng.angle();
    const double speed = rng.uniform(0.1, 0.5);
    obstacles << "[[obstacles]]\nkind = \"circle\"\ncenter_m = [" << rng.uniform(20.0, 80.0) << ", "
              << rng.uniform(20.0, 80.0) << "]\nradius_m = " << rng.uniform(1.0, 3.0) << "\nvelocity_mps = ["
              << speed * std::cos(heading) << ", " << speed * std::sin(heading) << "]\n\n";
  }
  s = s.substr(0, first) + obstacles.str() + s.substr(output);
  // Random starts at least 3 m apart (the loader refuses those too near an obstacle): replace
  // each `start = [...]` in turn.
  std::vector<Vec2> starts;
  std::size_t at = 0;
  while ((at = s.find("start = [", at)) != std::string::npos) {
    const std::size_t end = s.find(']', at);
    Vec2 q;
    bool apart = false;
    while (!apart) {
      q = Vec2(rng.uniform(3.0, 97.0), rng.uniform(3.0, 97.0));
      apart = true;
      for (const Vec2& other : starts) apart = apart && (q - other).norm() >= 3.0;
    }
    starts.push_back(q);
    std::ostringstream start;
    start.precision(10);
    start << "start = [" << q.x() << ", " << q.y() << ", " << rng.angle() << "]";
    s.replace(at, end + 1 - at, start.str());
    at += start.str().size();
  }
  // No map pictures: they would have to fall within the shorter run.
  const std::size_t maps = s.find("task_map_times_s = ");
  s.replace(maps, s.find('\n', maps) - maps, "task_map_times_s = []");
  const std::size_t duration = s.find("duration_s = ");
  s.replace(duration, s.find('\n', duration) - duration, "duration_s = " + std::to_string(duration_s));
  return s;
}

}  // namespace dfcov::test
