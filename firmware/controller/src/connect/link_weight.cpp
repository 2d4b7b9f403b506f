#include "dfcov/controller/connect/link_weight.hpp"

#include <cmath>

namespace dfcov::ctrl {

LinkWeight link_weight(const ConnectivityParams& params, double distance_m) {
  const double range_m = params.range_m;
  if (!(distance_m < range_m)) return {};  // also a NaN distance: no link
  const double rho = distance_m < 0.0 ? 0.0 : distance_m;
  const double inv_var = 1.0 / (params.weight_sigma_m * params.weight_sigma_m);
  const double gauss = std::exp(-0.5 * rho * rho * inv_var);
  const double gauss_slope = -rho * inv_var * gauss;
  const double fade_from_m = params.fade_share * range_m;
  if (rho <= fade_from_m) return {gauss, gauss_slope};
  // smoothstep 1 − 3s² + 2s³ on [fade_from, R]: value and slope meet 1 and 0 at both ends (C¹).
  const double width_m = range_m - fade_from_m;
  const double s = (rho - fade_from_m) / width_m;
  const double fade = 1.0 - s * s * (3.0 - 2.0 * s);
  const double fade_slope = -6.0 * s * (1.0 - s) / width_m;
  return {gauss * fade, gauss_slope * fade + gauss * fade_slope};
}

}  // namespace dfcov::ctrl
