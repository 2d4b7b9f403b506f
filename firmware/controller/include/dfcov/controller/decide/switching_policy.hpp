#pragma once
// The local switching policy of §2.3 (docs/framework.md §7): every agent decides by itself, from
// what it knows now, whether it covers, follows a waypoint or waits. "∂ξ/∂p_i = 0" is read as
// "below stall_gradient"; leaving a waypoint needs the larger recover_gradient, so the mode does
// not chatter around one threshold.
#include <cstdint>

#include "dfcov/common/status.hpp"

namespace dfcov::ctrl {

enum class Mode : std::uint8_t {
  coverage = 0,  // descending ξ (set C)
  stopped = 1,   // no usable input or no mission: commands zero
  waypoint = 2,  // driven to the closest uncovered point (set W)
  idle = 3,      // nothing left to cover within reach (set I)
};

const char* mode_name(Mode mode);

struct SwitchingParams {
  double stall_gradient = 0.5;    // |β ∂ξ/∂p_i| below this is a local deadlock
  double recover_gradient = 2.0;  // above this the agent covers again (> stall_gradient)
  double reach_m = 1.0;           // a waypoint closer than this is reached
  double uncovered_share = 0.02;  // a cell is uncovered while d* > share·C*
  double claim_exclusion_m = 10.0;  // candidates this close to a neighbour's waypoint are not taken
  double claim_timeout_s = 5.0;     // a neighbour's claim not repeated for this long is forgotten
  double idle_recheck_s = 5.0;      // an idle agent looks for uncovered points this often
};

Status validate(const SwitchingParams& params);

struct SwitchingInput {
  Mode mode = Mode::coverage;
  double gradient_norm = 0.0;     // |β ∂ξ/∂p_i|
  bool crowded = false;           // another agent within R
  bool waypoint_reached = false;
  bool waypoint_covered = false;  // the waypoint's cell is no longer uncovered
  bool recheck_due = false;       // idle long enough to look again
};

enum class Switch : std::uint8_t {
  stay = 0,
  to_coverage = 1,    // rule 4, recovery (2.31)
  find_waypoint = 2,  // rules 2, 3, 5, 6: the caller searches U*; a waypoint → W, none → I
};

// Rule 1 first: while another agent is within R nothing changes.
Switch decide_switch(const SwitchingParams& params, const SwitchingInput& input);

}  // namespace dfcov::ctrl
