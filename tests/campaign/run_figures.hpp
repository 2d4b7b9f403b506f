#pragma once
// The figures of one finished `dfsim run` that the fault campaigns judge, read from its output
// folder (summary.json and metrics.csv). The closest pair is taken from metrics.csv, one row per
// logged step; the campaign's scenarios log every step, so it is the closest pair at every step
// (rows == steps + 1 says so), not one in ten.
#include <string>

namespace dfcov::campaign {

struct RunFigures {
  std::string error;             // empty when the folder was read
  int agents = 0;
  long steps = 0;                // simulated steps (summary.json)
  long rows = 0;                 // rows of metrics.csv
  double min_pair_m = 0.0;       // smallest min_pair_distance over every row
  double min_pair_t_s = 0.0;     // when
  double summary_min_pair_m = 0.0;  // summary.json run.min_pair_distance, the same minimum
  // Between logged steps (agents.csv): each pair's closest approach with both moving in a straight
  // line from one logged pose to the next. Exact for single integrators; for a unicycle the chord
  // of its arc, off by at most the arc's sagitta (v·T·ω·T/8: 6 mm at 4.41 m/s and 4 rad/s).
  double chord_min_pair_m = 0.0;
  long max_collisions = 0;       // most pairs closer than r at one logged step
  long controller_errors = 0;    // summed over the agents
  long ticks = 0;                // in-process only: every agent's ticks
  long ticks_guarded = 0;        // ... whose step the safety guard shortened
  long messages_sent = 0;        // in-process only: radio deliveries attempted
  long messages_lost = 0;        // ... and lost
  int dead_agents = 0;           // process mode: agents that missed a StepDone (or were killed)
  double final_xi_norm = 0.0;
  double final_covered_fraction = 0.0;
  double completion_s = -1.0;    // first logged step with ξ/ξ0 ≤ 0.01; −1 if never
};

RunFigures read_run_figures(const std::string& out_dir);

}  // namespace dfcov::campaign
