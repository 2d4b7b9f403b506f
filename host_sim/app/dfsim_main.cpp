// dfsim: the host simulator's command line.
//   dfsim run SCENARIO --out DIR [--mode in-process] [--quiet]
//   dfsim check SCENARIO
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "report/run_outputs.hpp"
#include "runner/in_process_runner.hpp"
#include "scenario/scenario.hpp"

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

bool load_or_report(const std::string& path, dfcov::sim::Scenario& scenario) {
  dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_file(path);
  for (const auto& e : load.errors) std::cerr << e.to_string() << '\n';
  if (!load.scenario) return false;
  scenario = std::move(*load.scenario);
  return true;
}

int run(const std::string& path, const std::string& out_dir, const std::string& mode, bool quiet) {
  dfcov::sim::Scenario scenario;
  if (!load_or_report(path, scenario)) return kExitBadInput;
  if (mode != "in-process") {
    std::cerr << "dfsim: mode '" << mode << "' is not available in this build (only in-process)\n";
    return kExitBadInput;
  }
  auto progress = [&](double t_s, double duration_s) {
    if (quiet) return;
    std::fprintf(stderr, "\r%s: t = %7.2f / %.2f s", scenario.name.c_str(), t_s, duration_s);
  };
  dfcov::sim::InProcessResult result = dfcov::sim::run_in_process(scenario, progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!result.error.empty()) {
    std::cerr << "dfsim: " << result.error << '\n';
    return kExitRunFailed;
  }
  const dfcov::sim::WrittenOutputs written =
      dfcov::sim::write_run_outputs(scenario, result.log, out_dir);
  if (!written.error.empty()) {
    std::cerr << "dfsim: " << written.error << '\n';
    return kExitRunFailed;
  }
  const auto& last = result.log.metrics.back();
  std::printf("%s: %lld steps in %.2f s wall; xi/xi0 = %.4f, min pair distance %.3f m, collisions %d\n",
              scenario.name.c_str(), static_cast<long long>(result.log.steps), result.log.wall_time_s,
              last.xi_norm, last.truth.min_pair_distance_m, last.truth.collisions);
  std::printf("%s: outputs in %s\n", scenario.name.c_str(), out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dfsim: host simulator for the dfcov coverage-control firmware"};
  app.require_subcommand(1);

  std::string scenario_path;
  std::string out_dir;
  std::string mode = "in-process";
  bool quiet = false;
  CLI::App* run_cmd = app.add_subcommand("run", "run a scenario and write its outputs");
  run_cmd->add_option("scenario", scenario_path, "scenario file (TOML)")->required();
  run_cmd->add_option("--out", out_dir, "output folder (created if missing)")->required();
  run_cmd->add_option("--mode", mode, "in-process (default)")->check(CLI::IsMember({"in-process", "processes"}));
  run_cmd->add_flag("--quiet", quiet, "no progress line");

  std::string check_path;
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scenario file and exit");
  check_cmd->add_option("scenario", check_path, "scenario file (TOML)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  if (*run_cmd) return run(scenario_path, out_dir, mode, quiet);
  dfcov::sim::Scenario scenario;
  if (!load_or_report(check_path, scenario)) return kExitBadInput;
  std::printf("%s: ok (%zu agents, %d x %d cells)\n", scenario.name.c_str(), scenario.agents.size(),
              scenario.grid.cols, scenario.grid.rows);
  return 0;
}
