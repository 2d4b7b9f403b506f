#pragma once
// Decentralised estimate of the algebraic connectivity λ2 of the team's communication graph
// (docs/framework.md §12.2): a deflated power iteration on the Laplacian, state x_i, whose
// averages Ave(x) and Ave(x²) each agent tracks by PI average consensus (z, w per signal).
// At equilibrium x = ±√(N·(1 − k2λ2/k3))·v2, so λ̂2 = (k3/k2)(1 − Ave(x²)).
//
// One round: take the neighbours' latest states (ConnectivityMessage), integrate the
// estimator's equations over the round's share of the period with them held, publish the new
// state. The caller runs rounds_per_period rounds per control period, each with a message
// exchange; the integration takes as many sub-steps as the own gains and degree need to be
// stable (at most kMaxConsensusSubsteps), so a dense team cannot make it diverge.
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/geometry.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"

namespace dfcov::ctrl {

struct ConsensusState {
  double x = 0.0;        // the power iteration's state, ≈ √(N·Ave(x²))·v2_i
  double z_mean = 0.0;   // ≈ Ave(x)
  double w_mean = 0.0;   // its PI integrator
  double z_square = 0.0; // ≈ Ave(x²)
  double w_square = 0.0;
};

// What an agent sends every round: fixed size (docs/dds.md, topic ConnectivityState).
struct ConnectivityMessage {
  std::uint16_t source_id = 0;
  double time_s = 0.0;  // when the state and the position were taken
  double x_m = 0.0;     // the sender's position, for the link weight
  double y_m = 0.0;
  ConsensusState state{};
};

inline constexpr std::int32_t kMaxConsensusSubsteps = 16;

// λ̂2 = (k3/k2)(1 − Ave(x²)) from an agent's tracked Ave(x²): what it estimates, whoever reads
// its state (the agent itself, or a simulator listening to its messages).
constexpr double lambda2_from(const ConnectivityParams& params, double z_square) {
  return params.k3 / params.k2 * (1.0 - z_square);
}

class Lambda2Estimator {
 public:
  // The initial x comes from the id, so no two agents start equal (a consensus start would
  // hold x on the null direction 1 for ever).
  Status configure(const ConnectivityParams& params, std::uint16_t own_id);

  // Keeps the newest message of each neighbour. Errors: not_finite, invalid_argument (own id,
  // id 0), capacity_exceeded (more fresh neighbours than kMaxNeighbours; the stalest entry
  // is replaced when one is older than message_timeout_s). A message not newer than the one
  // kept changes nothing and returns ok.
  Status receive(const ConnectivityMessage& message);

  // One consensus round of dt_s at time_s, the agent at own_position. Neighbours whose state
  // is older than message_timeout_s, or who are beyond R_com, take no part.
  Status round(double time_s, const Vec2& own_position, double dt_s);

  ConnectivityMessage message(double time_s, const Vec2& own_position) const;
  double lambda2() const;  // 0 when the last round had no link

  // ∂λ̂2/∂p_i = Σ_j a'(ρ_ij)·(p_i − p_j)/ρ_ij·(v̂_i − v̂_j)², v̂ = x/√(N·Ave(x²)) (§12.3).
  Vec2 lambda2_gradient(double time_s, const Vec2& own_position) const;
  std::int32_t links() const { return links_; }  // neighbours that took part in the last round
  const ConsensusState& state() const { return state_; }

 private:
  bool usable(const ConnectivityMessage& m, double time_s) const;

  ConnectivityParams params_{};
  std::uint16_t own_id_ = 0;
  bool configured_ = false;
  ConsensusState state_{};
  std::int32_t links_ = 0;
  FixedVector<ConnectivityMessage, kMaxNeighbours> neighbours_{};
};

}  // namespace dfcov::ctrl
