#pragma once
// Task error (TEF), penalty and the cost ξ of docs/framework.md §4.
#include <cstdint>

#include "dfcov/common/grid.hpp"
#include "dfcov/common/span.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::ctrl {

class TaskField;

enum class ErrorKind : std::uint8_t {
  absolute = 0,  // e = d* − d (1.15)
  relative = 1,  // e_r = d*/(d + c) (1.16), penalised as f(e_r − 1): fulfilled at e_r ≤ 1
};

struct CostParams {
  ErrorKind error_kind = ErrorKind::absolute;
  double relative_offset = 1.0;  // c > 0 of (1.16)
  std::int32_t penalty_exponent = 2;  // p of (1.18), 2 ≤ p ≤ 8
};

Status validate(const CostParams& params);

// f(e) = max(0, e)^p and its derivative.
double penalty(double error, std::int32_t exponent);
double penalty_derivative(double error, std::int32_t exponent);

// A bound of |d²f/dd²| over coverages d ≥ 0 when d* ≤ max_desired: what the descent check
// needs to bound the effect of neighbours moving in the same tick.
double penalty_curvature_bound(const CostParams& params, double max_desired);

// The integrand of ξ at one cell (without σ and cell area) and its derivative with respect to
// the coverage d at that cell; ∂ξ/∂p_i follows by the chain rule through ∂d_i/∂p_i.
struct CellCost {
  double cost = 0.0;
  double dcost_dcoverage = 0.0;
};
CellCost cell_cost(const CostParams& params, double desired, double coverage);

// ξ over the whole map (1.17) for a given coverage map d (one value per cell) and weights σ
// (one per cell; an empty span means σ = 1). Used for ground truth and tests, not in a tick.
double total_cost(const TaskField& task, const CostParams& params, Span<const double> coverage,
                  Span<const float> weights);

}  // namespace dfcov::ctrl
