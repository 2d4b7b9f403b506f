#include "dfcov/controller/task/cost.hpp"

#include <cmath>

#include "dfcov/controller/task/task_field.hpp"
#include "dfcov/controller/task/weighted_cells.hpp"

namespace dfcov::ctrl {

namespace {
double integer_power(double base, std::int32_t exponent) {
  double result = 1.0;
  for (std::int32_t i = 0; i < exponent; ++i) result *= base;
  return result;
}
}  // namespace

Status validate(const CostParams& params) {
  if (params.penalty_exponent < 2 || params.penalty_exponent > 8) return Status::invalid_argument;
  if (params.error_kind == ErrorKind::relative) {
    if (!std::isfinite(params.relative_offset)) return Status::not_finite;
    if (params.relative_offset <= 0.0) return Status::invalid_argument;
  } else if (params.error_kind != ErrorKind::absolute) {
    return Status::invalid_argument;
  }
  return Status::ok;
}

double penalty(double error, std::int32_t exponent) {
  return error > 0.0 ? integer_power(error, exponent) : 0.0;
}

double penalty_derivative(double error, std::int32_t exponent) {
  return error > 0.0 ? exponent * integer_power(error, exponent - 1) : 0.0;
}

double penalty_curvature_bound(const CostParams& params, double max_desired) {
  const std::int32_t p = params.penalty_exponent;
  if (params.error_kind == ErrorKind::absolute) {
    // f(e) = max(0, e)^p with 0 ≤ e ≤ d*: f'' ≤ p(p − 1)·d*^(p−2).
    return p * (p - 1) * integer_power(max_desired, p - 2);
  }
  // f(d*/(d + c) − 1): with u = d + c ≥ c and e = d*/u − 1 ≤ d*/c, differentiating twice in d
  // gives f''(e)·d*²/u⁴ + f'(e)·2d*/u³ ≤ p(p−1)E^(p−2)·d*²/c⁴ + p E^(p−1)·2d*/c³, E = d*/c.
  const double c = params.relative_offset;
  const double e_max = max_desired / c;
  return p * (p - 1) * integer_power(e_max, p - 2) * max_desired * max_desired / (c * c * c * c) +
         p * integer_power(e_max, p - 1) * 2.0 * max_desired / (c * c * c);
}

CellCost cell_cost(const CostParams& params, double desired, double coverage) {
  CellCost out;
  if (params.error_kind == ErrorKind::absolute) {
    const double error = desired - coverage;
    out.cost = penalty(error, params.penalty_exponent);
    out.dcost_dcoverage = -penalty_derivative(error, params.penalty_exponent);
    return out;
  }
  const double denominator = coverage + params.relative_offset;
  const double error = desired / denominator - 1.0;
  out.cost = penalty(error, params.penalty_exponent);
  out.dcost_dcoverage = -penalty_derivative(error, params.penalty_exponent) * desired /
                        (denominator * denominator);
  return out;
}

double total_cost(const TaskField& task, const CostParams& params, Span<const double> coverage,
                  Span<const float> weights) {
  const GridSpec& grid = task.grid();
  double sum = 0.0;
  for_each_weighted_cell(grid, grid.whole(), weights, [&](std::int32_t, std::int32_t, std::size_t cell, const Vec2& q,
                                                         double weight) {
    sum += weight * cell_cost(params, task.desired(cell, q), coverage[cell]).cost;
  });
  return sum * grid.cell_area_m2();
}

}  // namespace dfcov::ctrl
