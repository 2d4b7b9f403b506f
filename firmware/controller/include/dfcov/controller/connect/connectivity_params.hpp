#pragma once
// Connectivity preservation (docs/framework.md §12): every parameter, its default, its range
// and what it means, in one table that the scenario reader, the agent file reader, the
// --help texts and validate() all read. Nothing else spells these names or bounds.
#include <cstddef>
#include <cstdint>

#include "dfcov/common/status.hpp"

namespace dfcov::ctrl {

struct ConnectivityParams {
  bool enabled = false;
  // A leader keeps the estimator running (the others need its state) but ignores the
  // connectivity term: it explores, and the followers keep the graph connected around it.
  bool leader = false;
  std::uint16_t team_size = 0;  // N, for the Fiedler vector's normalisation; ≥ 2 when enabled
  std::int32_t rounds_per_period = 8;  // consensus rounds (message exchanges) per control period

  double range_m = 30.0;          // R_com: no link beyond it
  double weight_sigma_m = 15.0;   // σ_c of a_ij = exp(−ρ²/2σ_c²)·fade(ρ)
  double fade_share = 0.8;        // the C¹ fade to 0 at R_com starts at fade_share·R_com
  double k1 = 8.0;                // deflation gain: pushes Ave(x) to 0; in continuous time λ̂2
                                  // saturates at k1/k2 (with R rounds a period: validate() below)
  double k2 = 2.0;                // power-iteration gain on −L x
  double k3 = 20.0;               // normalisation gain, > k1
  double consensus_gamma = 10.0;  // γ of the PI average consensus
  double consensus_kp = 40.0;     // K_P
  double consensus_ki = 40.0;     // K_I
  double barrier_epsilon = 0.25;  // ε: the barrier V = coth(λ̂2 − ε) grows without bound at ε
  double barrier_gain = 200.0;    // k_c
  double barrier_floor = 0.02;    // λ̂2 − ε is taken ≥ this: bounds the barrier's slope
  double message_timeout_s = 0.5; // a neighbour's estimator state older than this is not used
};

// One row of the table: a real-valued parameter.
struct ConnectivityRealField {
  const char* key;
  double ConnectivityParams::*member;
  double min;
  double max;
  bool min_open;  // true: the value must be > min; false: ≥ min
  const char* doc;
};

inline constexpr double kConnectivityUnbounded = 1e300;

inline constexpr ConnectivityRealField kConnectivityRealFields[] = {
    {"range_m", &ConnectivityParams::range_m, 0.0, kConnectivityUnbounded, true,
     "R_com, m: agents farther apart share no link"},
    {"weight_sigma_m", &ConnectivityParams::weight_sigma_m, 0.0, kConnectivityUnbounded, true,
     "σ_c, m, of the link weight exp(−ρ²/2σ_c²)"},
    {"fade_share", &ConnectivityParams::fade_share, 0.0, 0.99, false,
     "the weight fades smoothly to 0 between fade_share·R_com and R_com"},
    {"k1", &ConnectivityParams::k1, 0.0, kConnectivityUnbounded, true, "deflation gain of the λ2 estimator"},
    {"k2", &ConnectivityParams::k2, 0.0, kConnectivityUnbounded, true, "power-iteration gain of the λ2 estimator"},
    {"k3", &ConnectivityParams::k3, 0.0, kConnectivityUnbounded, true, "normalisation gain of the λ2 estimator"},
    {"consensus_gamma", &ConnectivityParams::consensus_gamma, 0.0, kConnectivityUnbounded, true,
     "γ of the PI average consensus"},
    {"consensus_kp", &ConnectivityParams::consensus_kp, 0.0, kConnectivityUnbounded, true,
     "K_P of the PI average consensus"},
    {"consensus_ki", &ConnectivityParams::consensus_ki, 0.0, kConnectivityUnbounded, true,
     "K_I of the PI average consensus"},
    {"barrier_epsilon", &ConnectivityParams::barrier_epsilon, 0.0, kConnectivityUnbounded, true,
     "ε: the connectivity barrier coth(λ̂2 − ε) is infinite at ε"},
    {"barrier_gain", &ConnectivityParams::barrier_gain, 0.0, kConnectivityUnbounded, false,
     "k_c, the weight of the connectivity term"},
    {"barrier_floor", &ConnectivityParams::barrier_floor, 0.0, kConnectivityUnbounded, true,
     "λ̂2 − ε is taken at least this large, so the barrier's slope stays finite"},
    {"message_timeout_s", &ConnectivityParams::message_timeout_s, 0.0, kConnectivityUnbounded, true,
     "s: a neighbour's estimator state older than this is not used"},
};

inline constexpr std::int32_t kMaxConsensusRounds = 32;

// not_finite for a NaN; invalid_argument for a value outside its row's range, k1 ≥ k3, or
// rounds outside [1, kMaxConsensusRounds]. The estimate is faithful for λ2 < k1/k2; what a team
// connected more strongly reads depends on R and the team (docs/framework.md §12.2).
// Disabled parameters are checked too: a file that sets them wrong is wrong either way.
Status validate(const ConnectivityParams& params);

// The table row that holds `key`, or nullptr.
const ConnectivityRealField* find_connectivity_field(const char* key);

}  // namespace dfcov::ctrl
