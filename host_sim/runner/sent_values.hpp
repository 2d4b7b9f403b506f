#pragma once
// What each simulated agent's coverage pass evaluated for the samples it sent. A sample's pose
// is credited when the source's next sample arrives (CoverageEstimate::add_sample), by every
// receiver and by the truth: N agents evaluate the same ADF at the same pose on the same grid
// N times a step. The in-process runner keeps the sender's values instead and offers them;
// the estimate takes them only for that very pose, ADF, grid and window (the same bits as
// evaluating), and evaluates the ADF itself otherwise (a delayed or lost sample). A robot has
// no such shortcut: its receivers evaluate what they receive.
#include <array>
#include <cstddef>
#include <vector>

#include "dfcov/controller/agent_controller.hpp"

namespace dfcov::sim {

class SentValues {
 public:
  // After the agent broadcast own_sample(): its values become the last sample's, and the last
  // sample's those of the one before.
  void sent(const ctrl::AgentController& agent);
  // For a receiver of the last sample: the pose that sample ends (the one before it).
  const ctrl::EvaluatedAdf* before_last() const { return held(1 - last_); }
  // For the truth at the next step: the last sample's pose.
  const ctrl::EvaluatedAdf* last() const { return held(last_); }

 private:
  struct Copy {
    ctrl::EvaluatedAdf adf{};  // values points into `values`
    std::vector<double> values;
    bool known = false;
  };
  const ctrl::EvaluatedAdf* held(std::size_t k) const { return copies_[k].known ? &copies_[k].adf : nullptr; }

  std::array<Copy, 2> copies_{};
  std::size_t last_ = 0;
};

}  // namespace dfcov::sim
