#include "sweep/sweep_plan.hpp"

#include <cstdio>
#include <set>

namespace dfcov::sim {

SweepPlan plan_sweep(const std::string& scenario_path, const std::vector<SweepAxis>& axes,
                     const std::string& out_dir) {
  SweepPlan plan;
  plan.scenario_path = scenario_path;
  plan.axes = axes;
  std::set<std::string> keys;
  for (const SweepAxis& axis : axes) {
    if (!keys.insert(axis.key).second) plan.errors.push_back("--set " + axis.key + " is given twice");
  }
  if (!plan.errors.empty()) return plan;
  // Errors that every combination shares (a key the loader does not know) are told once.
  std::set<std::string> told;
  const std::vector<std::vector<ScenarioOverride>> combinations = sweep_combinations(axes);
  for (std::size_t k = 0; k < combinations.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "run_%03zu", k);
    plan.runs.push_back({out_dir + '/' + name, combinations[k]});
    const ScenarioLoad load = load_scenario_file(scenario_path, combinations[k]);
    for (const ScenarioError& e : load.errors) {
      const std::string text = e.to_string();
      if (!told.insert(text).second) continue;
      plan.errors.push_back(text + "  [with " + overrides_text(combinations[k]) + ']');
    }
  }
  return plan;
}

}  // namespace dfcov::sim
