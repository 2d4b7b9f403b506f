#pragma once
// The cell cost f(e) and its slope in the coverage, specialised at compile time on the error
// kind and the exponent (docs/framework.md §4), so the window loops have no branch or loop
// per cell and vectorise. `dispatch_penalty` picks the specialisation once per pass.
#include <cstdint>

#include "dfcov/controller/task/cost.hpp"

namespace dfcov::ctrl {

// kExponent 0: the exponent is read at run time (p = 4 … 8, rare).
template <ErrorKind kKind, std::int32_t kExponent>
struct PenaltyKernel {
  std::int32_t exponent = kExponent;
  double offset = 1.0;  // c of the relative error

  // The exponent p, a constant the compiler folds in the specialisations.
  std::int32_t p() const { return kExponent != 0 ? kExponent : exponent; }
  static double power(double m, std::int32_t k) {
    double r = 1.0;
    for (std::int32_t i = 0; i < k; ++i) r *= m;
    return r;
  }
  // f at a cell with demand d* and coverage d.
  double cost(double desired, double coverage) const {
    const double m = margin(desired, coverage);
    return power(m, p());
  }
  // ∂f/∂d at a cell (≤ 0: more coverage never costs more).
  double slope(double desired, double coverage) const {
    const double m = margin(desired, coverage);
    const double df_de = p() * power(m, p() - 1);
    if constexpr (kKind == ErrorKind::absolute) {
      return -df_de;
    } else {
      const double u = coverage + offset;
      return -df_de * desired / (u * u);
    }
  }
  // A bound of ∂²f/∂d² over every coverage in [coverage − reach, coverage + reach] (and ≥ 0):
  // 0 where the penalty cannot be curved there (docs/framework.md §9.2).
  double curvature(double desired, double coverage, double reach) const {
    const double lowest = coverage > reach ? coverage - reach : 0.0;
    const double m = margin(desired, lowest);  // f'' and f' grow as d falls, in both kinds
    const std::int32_t k = p();
    const double pp = static_cast<double>(k * (k - 1));
    if constexpr (kKind == ErrorKind::absolute) {
      return m > 0.0 ? pp * power(m, k - 2) : 0.0;
    } else {
      const double u = lowest + offset;
      const double q = desired / (u * u);
      return m > 0.0 ? pp * power(m, k - 2) * q * q + k * power(m, k - 1) * 2.0 * q / u : 0.0;
    }
  }
  // max(0, e): the error that is penalised.
  double margin(double desired, double coverage) const {
    double e;
    if constexpr (kKind == ErrorKind::absolute) {
      e = desired - coverage;
    } else {
      e = desired / (coverage + offset) - 1.0;
    }
    return e > 0.0 ? e : 0.0;
  }
};

// Calls run(kernel) with the specialisation that matches `params`.
template <typename Run>
decltype(auto) dispatch_penalty(const CostParams& params, Run&& run) {
  const double c = params.relative_offset;
  const std::int32_t p = params.penalty_exponent;
  if (params.error_kind == ErrorKind::absolute) {
    if (p == 2) return run(PenaltyKernel<ErrorKind::absolute, 2>{2, c});
    if (p == 3) return run(PenaltyKernel<ErrorKind::absolute, 3>{3, c});
    return run(PenaltyKernel<ErrorKind::absolute, 0>{p, c});
  }
  if (p == 2) return run(PenaltyKernel<ErrorKind::relative, 2>{2, c});
  if (p == 3) return run(PenaltyKernel<ErrorKind::relative, 3>{3, c});
  return run(PenaltyKernel<ErrorKind::relative, 0>{p, c});
}

}  // namespace dfcov::ctrl
