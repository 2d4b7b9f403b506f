#include "dfcov/controller/connect/lambda2_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/connect/link_weight.hpp"

namespace dfcov::ctrl {

namespace {
// Explicit Euler is stable for h·|λ| < 2 on real modes; half of that leaves room for the
// complex pair of the PI consensus.
constexpr double kStableStepTimesRate = 0.5;
// At equilibrium |x_i| ≤ √N; a state far beyond means a transient that must not overflow.
constexpr double kStateLimitTimesRootN = 4.0;
// Below this Ave(x²) the Fiedler vector's normalisation says nothing (the state is collapsing).
constexpr double kSmallestSquareMean = 1e-3;

bool state_is_finite(const ConsensusState& s) {
  return std::isfinite(s.x) && std::isfinite(s.z_mean) && std::isfinite(s.w_mean) && std::isfinite(s.z_square) &&
         std::isfinite(s.w_square);
}

ConsensusState initial_state(std::uint16_t id) {
  // The golden-ratio sequence spreads ids over [−1, 1) so that neighbours never start equal.
  const double u = std::fmod(static_cast<double>(id) * 0.6180339887498949, 1.0);
  ConsensusState s;
  s.x = 2.0 * u - 1.0;
  return s;
}

// Sums over the neighbours that take part in a round: Σ a_ij and Σ a_ij·(state of j).
struct NeighbourSums {
  double degree = 0.0;
  ConsensusState weighted{};
};
}  // namespace

Status Lambda2Estimator::configure(const ConnectivityParams& params, std::uint16_t own_id) {
  configured_ = false;
  const Status s = validate(params);
  if (!is_ok(s)) return s;
  if (own_id == 0) return Status::invalid_argument;
  params_ = params;
  own_id_ = own_id;
  state_ = initial_state(own_id);
  links_ = 0;
  neighbours_.clear();
  configured_ = true;
  return Status::ok;
}

Status Lambda2Estimator::receive(const ConnectivityMessage& m) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(m.time_s) || !std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !state_is_finite(m.state)) {
    return Status::not_finite;
  }
  if (m.source_id == 0 || m.source_id == own_id_) return Status::invalid_argument;
  for (ConnectivityMessage& known : neighbours_) {
    if (known.source_id != m.source_id) continue;
    if (m.time_s > known.time_s) known = m;
    return Status::ok;
  }
  if (is_ok(neighbours_.push_back(m))) return Status::ok;
  // Full: a stale entry makes room; a fresh team larger than the capacity does not.
  ConnectivityMessage* oldest = neighbours_.begin();
  for (ConnectivityMessage& k : neighbours_) oldest = k.time_s < oldest->time_s ? &k : oldest;
  if (m.time_s - oldest->time_s <= params_.message_timeout_s) return Status::capacity_exceeded;
  *oldest = m;
  return Status::ok;
}

bool Lambda2Estimator::usable(const ConnectivityMessage& m, double time_s) const {
  return time_s - m.time_s <= params_.message_timeout_s;
}

Status Lambda2Estimator::round(double time_s, const Vec2& own_position, double dt_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(time_s) || !is_finite(own_position) || !std::isfinite(dt_s)) return Status::not_finite;
  if (!(dt_s > 0.0)) return Status::invalid_argument;

  NeighbourSums sums;
  links_ = 0;
  for (const ConnectivityMessage& m : neighbours_) {
    if (!usable(m, time_s)) continue;
    const double a = link_weight(params_, (Vec2(m.x_m, m.y_m) - own_position).norm()).value;
    if (!(a > 0.0)) continue;
    ++links_;
    sums.degree += a;
    sums.weighted.x += a * m.state.x;
    sums.weighted.z_mean += a * m.state.z_mean;
    sums.weighted.w_mean += a * m.state.w_mean;
    sums.weighted.z_square += a * m.state.z_square;
    sums.weighted.w_square += a * m.state.w_square;
  }

  const ConnectivityParams& p = params_;
  const double d = sums.degree;
  // The fastest rate of the own equations with the neighbours held sets the sub-step.
  const double consensus_rate = p.consensus_gamma + (p.consensus_kp + p.consensus_ki) * d;
  const double power_rate = p.k1 + p.k2 * d + p.k3 * std::max(1.0, std::fabs(state_.z_square - 1.0));
  const double rate = std::max(consensus_rate, power_rate);
  const auto substeps = static_cast<std::int32_t>(
      std::min<double>(kMaxConsensusSubsteps, std::max(1.0, std::ceil(dt_s * rate / kStableStepTimesRate))));
  const double h = dt_s / substeps;
  const double x_limit = kStateLimitTimesRootN * std::sqrt(static_cast<double>(p.team_size));

  ConsensusState s = state_;
  const ConsensusState& n = sums.weighted;
  for (std::int32_t k = 0; k < substeps; ++k) {
    // Σ_j a_ij (s_i − s_j) = d·s_i − Σ_j a_ij s_j
    const double lz_mean = d * s.z_mean - n.z_mean;
    const double lw_mean = d * s.w_mean - n.w_mean;
    const double lz_square = d * s.z_square - n.z_square;
    const double lw_square = d * s.w_square - n.w_square;
    const double lx = d * s.x - n.x;
    ConsensusState next;
    next.z_mean = s.z_mean + h * (p.consensus_gamma * (s.x - s.z_mean) - p.consensus_kp * lz_mean + p.consensus_ki * lw_mean);
    next.w_mean = s.w_mean - h * p.consensus_ki * lz_mean;
    next.z_square = s.z_square + h * (p.consensus_gamma * (s.x * s.x - s.z_square) - p.consensus_kp * lz_square +
                                      p.consensus_ki * lw_square);
    next.w_square = s.w_square - h * p.consensus_ki * lz_square;
    next.x = s.x + h * (-p.k1 * s.z_mean - p.k2 * lx - p.k3 * (s.z_square - 1.0) * s.x);
    next.x = std::clamp(next.x, -x_limit, x_limit);
    s = next;
  }
  if (!state_is_finite(s)) {
    state_ = initial_state(own_id_);  // start the estimate again rather than spread a NaN
    return Status::not_finite;
  }
  state_ = s;
  return Status::ok;
}

ConnectivityMessage Lambda2Estimator::message(double time_s, const Vec2& own_position) const {
  return ConnectivityMessage{own_id_, time_s, own_position.x(), own_position.y(), state_};
}

double Lambda2Estimator::lambda2() const {
  // Alone, the averages equal the own state and the equations settle on k1/k2, which would
  // read "well connected": an agent that hears nobody is in a graph whose λ2 is 0.
  if (!configured_ || links_ == 0) return 0.0;
  return lambda2_from(params_, state_.z_square);
}

Vec2 Lambda2Estimator::lambda2_gradient(double time_s, const Vec2& own_position) const {
  Vec2 gradient = Vec2::Zero();
  if (!configured_) return gradient;
  const double norm = static_cast<double>(params_.team_size) * std::max(kSmallestSquareMean, state_.z_square);
  for (const ConnectivityMessage& m : neighbours_) {
    if (!usable(m, time_s)) continue;
    const Vec2 away = own_position - Vec2(m.x_m, m.y_m);
    const double rho = away.norm();
    if (!(rho > 0.0)) continue;
    const LinkWeight w = link_weight(params_, rho);
    const double dx = state_.x - m.state.x;
    gradient += w.slope_per_m * (dx * dx / norm) / rho * away;
  }
  return gradient;
}

}  // namespace dfcov::ctrl
