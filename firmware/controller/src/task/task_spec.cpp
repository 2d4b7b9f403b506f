#include "dfcov/controller/task/task_spec.hpp"

#include <cmath>

namespace dfcov::ctrl {

Status validate(const TaskSpec& task) {
  switch (task.kind) {
    case TaskKind::uniform:
      if (!std::isfinite(task.uniform_level)) return Status::not_finite;
      return task.uniform_level > 0.0 ? Status::ok : Status::invalid_argument;
    case TaskKind::static_density: {
      if (task.density_source == DensitySource::raster) return Status::ok;
      if (task.density_source != DensitySource::sinusoid) return Status::invalid_argument;
      const SinusoidDensity& s = task.sinusoid;
      if (!std::isfinite(s.amplitude) || !std::isfinite(s.wavenumber_per_m) ||
          !std::isfinite(s.offset)) {
        return Status::not_finite;
      }
      // d* ≥ 0 everywhere: the sum of sin and cos never goes below −2.
      return s.offset - 2.0 * std::fabs(s.amplitude) >= 0.0 ? Status::ok
                                                            : Status::invalid_argument;
    }
    case TaskKind::target_assignment:
      if (task.targets.empty()) return Status::invalid_argument;
      for (const Target& target : task.targets) {
        if (!std::isfinite(target.x_m) || !std::isfinite(target.y_m)) return Status::not_finite;
        const Status s = validate(target.descriptor);
        if (!is_ok(s)) return s;
      }
      return Status::ok;
    case TaskKind::effective:
    case TaskKind::persistent: {
      if (!std::isfinite(task.required_coverage) || !std::isfinite(task.decay_rate_per_s)) {
        return Status::not_finite;
      }
      if (task.required_coverage <= 0.0) return Status::invalid_argument;
      const bool decay_fits = task.kind == TaskKind::effective ? task.decay_rate_per_s == 0.0
                                                                : task.decay_rate_per_s < 0.0;
      return decay_fits ? Status::ok : Status::invalid_argument;
    }
  }
  return Status::invalid_argument;
}

}  // namespace dfcov::ctrl
