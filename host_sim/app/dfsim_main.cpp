// dfsim: the host simulator's command line.
//   dfsim run SCENARIO --out DIR [--mode in-process|processes] [--realtime] [--quiet]
//   dfsim check SCENARIO
//   dfsim compare RUN_DIR... --out DIR
// Process mode (docs/processes.md) needs one vcan interface per robot: without them dfsim
// runs itself again under scripts/run-with-vcan.sh (natively or in user-mode Linux).
#include <CLI/CLI.hpp>
#include <string>

#include "dfcov/version.hpp"
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <vector>

#include "report/run_comparison.hpp"
#include "report/run_outputs.hpp"
#include "runner/in_process_runner.hpp"
#include "scenario/scenario.hpp"
#if DFCOV_SIM_HAS_PROCESSES
#include <chrono>

#include "processes/can_runner.hpp"
#include "processes/process_runner.hpp"
#endif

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

struct RunOptions {
  std::string mode = "in-process";
  bool quiet = false;
  bool realtime = false;
  std::string agent_executable;
  std::int64_t domain_id = -1;
  double step_timeout_s = 2.0;
  double join_timeout_s = 30.0;
  bool step_timeout_given = false;
  bool join_timeout_given = false;
};

constexpr double kUmlTimeoutStretch = 5.0;

struct ModeResult {
  dfcov::sim::RunLog log;
  std::string error;
};

#if DFCOV_SIM_HAS_PROCESSES
// Once a wall-clock second at most: simulated time, wall time and the real-time factor.
class ProgressLine {
 public:
  explicit ProgressLine(const std::string& name) : name_(name), start_(std::chrono::steady_clock::now()) {}
  void operator()(double t_s, double duration_s) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(1) && t_s < duration_s) return;
    last_ = now;
    const double wall_s = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "%s: t = %7.2f / %.2f s, wall %7.1f s, real-time factor %.3f\n", name_.c_str(), t_s,
                 duration_s, wall_s, wall_s > 0.0 ? t_s / wall_s : 0.0);
  }

 private:
  std::string name_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
};
#endif

int run(const std::string& path, const std::string& out_dir, const RunOptions& options,
        [[maybe_unused]] const std::vector<std::string>& argv_tail) {
  dfcov::sim::Scenario scenario;
  if (!load_or_report(path, scenario)) return kExitBadInput;
  ModeResult result;
#if DFCOV_SIM_HAS_PROCESSES
  dfcov::sim::ProcessResult processes;
#endif
  if (options.mode == "processes") {
#if DFCOV_SIM_HAS_PROCESSES
    if (const std::string refusal = dfcov::sim::process_mode_refusal(scenario); !refusal.empty()) {
      std::cerr << path << ": " << refusal << '\n';
      return kExitBadInput;
    }
    std::string prefix = dfcov::sim::vcan_prefix_from_environment();
    if (prefix.empty()) {
      if (!options.quiet) {
        std::fprintf(stderr, "dfsim: %s; running under %s with %zu vcan interfaces\n",
                     dfcov::sim::kernel_has_can() ? "no vcan interfaces given" : "this kernel has no CAN",
                     DFCOV_SIM_VCAN_RUNNER, scenario.agents.size());
      }
      const std::string e = dfcov::sim::reexec_under_vcan_runner(
          DFCOV_SIM_VCAN_RUNNER, static_cast<int>(scenario.agents.size()), argv_tail);
      std::cerr << "dfsim: " << e << '\n';
      return kExitRunFailed;
    }
    // Under user-mode Linux every system call costs ~100 times more (a clock read ~0.5 ms), so
    // the default wall-clock limits are stretched there; explicit limits are kept.
    const char* runner = std::getenv("DFCOV_CAN_RUNNER_USED");
    const double stretch = runner != nullptr && std::string(runner) == "uml" ? kUmlTimeoutStretch : 1.0;
    dfcov::sim::ProcessRunOptions p;
    p.out_dir = out_dir;
    p.agent_executable = options.agent_executable;
    p.can_prefix = prefix;
    p.domain_id = options.domain_id;
    p.realtime = options.realtime;
    p.step_timeout_s = options.step_timeout_given ? options.step_timeout_s : stretch * options.step_timeout_s;
    p.join_timeout_s = options.join_timeout_given ? options.join_timeout_s : stretch * options.join_timeout_s;
    ProgressLine line(scenario.name);
    dfcov::sim::ProgressFn progress;
    if (!options.quiet) progress = [&](double t_s, double duration_s) { line(t_s, duration_s); };
    processes = dfcov::sim::run_processes(scenario, p, progress);
    result.log = std::move(processes.log);
    result.error = processes.error;
#else
    std::cerr << "dfsim: mode 'processes' is not available in this build (no DDS or no Linux)\n";
    return kExitBadInput;
#endif
  } else {
    auto progress = [&](double t_s, double duration_s) {
      if (options.quiet) return;
      std::fprintf(stderr, "\r%s: t = %7.2f / %.2f s", scenario.name.c_str(), t_s, duration_s);
    };
    dfcov::sim::InProcessResult in_process = dfcov::sim::run_in_process(scenario, progress);
    if (!options.quiet) std::fprintf(stderr, "\n");
    result.log = std::move(in_process.log);
    result.error = in_process.error;
  }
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
#if DFCOV_SIM_HAS_PROCESSES
  if (options.mode == "processes") {
    if (const std::string e = dfcov::sim::add_process_summary(out_dir + "/summary.json", processes); !e.empty()) {
      std::cerr << "dfsim: " << e << '\n';
      return kExitRunFailed;
    }
    long peak_kb = 0;
    for (const auto& a : processes.agents) peak_kb = std::max(peak_kb, a.peak_rss_kb);
    std::printf("%s: dfagent peak RSS %ld kB (largest of %zu agents)\n", scenario.name.c_str(), peak_kb,
                processes.agents.size());
  }
#endif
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
  app.set_version_flag("--version", std::string("dfsim ") + dfcov::kVersionLine);
  app.option_defaults()->always_capture_default();  // --help shows every default
  app.require_subcommand(1);

  std::string scenario_path;
  std::string out_dir;
  RunOptions options;
  CLI::App* run_cmd = app.add_subcommand("run", "run a scenario and write its outputs");
  run_cmd->add_option("scenario", scenario_path, "scenario file (TOML)")->required();
  run_cmd->add_option("--out", out_dir, "output folder (created if missing)")->required();
  run_cmd->add_option("--mode", options.mode, "in-process (default) or processes (one dfagent per robot)")
      ->check(CLI::IsMember({"in-process", "processes"}));
  run_cmd->add_flag("--quiet", options.quiet, "no progress line");
  run_cmd->add_flag("--realtime", options.realtime, "processes: wall-clock pace, agents on their own timers");
  run_cmd->add_option("--agent", options.agent_executable, "processes: the agent program (default: dfagent next to dfsim)");
  run_cmd->add_option("--domain-id", options.domain_id, "processes: DDS domain (default: from the pid)");
  run_cmd->add_option("--step-timeout-s", options.step_timeout_s, "processes: wall-clock limit for a StepDone");
  run_cmd->add_option("--join-timeout-s", options.join_timeout_s,
                      "processes: wall-clock limit for every agent to be ready");

  std::string check_path;
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scenario file and exit");
  check_cmd->add_option("scenario", check_path, "scenario file (TOML)")->required();

  std::vector<std::string> compare_folders;
  std::vector<std::string> compare_labels;
  std::string compare_out;
  CLI::App* compare_cmd =
      app.add_subcommand("compare", "draw finished runs side by side (xi/xi0 and the true lambda2)");
  compare_cmd->add_option("runs", compare_folders, "run output folders (dfsim run --out)")->required();
  compare_cmd->add_option("--label", compare_labels, "legend text per run, in order (default: folder names)");
  compare_cmd->add_option("--out", compare_out, "folder for the pictures")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  options.step_timeout_given = run_cmd->count("--step-timeout-s") > 0;
  options.join_timeout_given = run_cmd->count("--join-timeout-s") > 0;
  if (*run_cmd) return run(scenario_path, out_dir, options, std::vector<std::string>(argv + 1, argv + argc));
  if (*compare_cmd) {
    if (!compare_labels.empty() && compare_labels.size() != compare_folders.size()) {
      std::cerr << "dfsim compare: " << compare_labels.size() << " labels for " << compare_folders.size() << " runs\n";
      return kExitBadInput;
    }
    std::vector<dfcov::sim::ComparedRun> runs;
    for (std::size_t i = 0; i < compare_folders.size(); ++i) {
      runs.push_back({compare_folders[i], compare_labels.empty() ? std::string() : compare_labels[i]});
    }
    std::string error;
    for (const std::string& file : dfcov::sim::write_run_comparison(runs, compare_out, error)) {
      std::printf("%s\n", file.c_str());
    }
    if (!error.empty()) {
      std::cerr << "dfsim compare: " << error << '\n';
      return kExitBadInput;
    }
    return 0;
  }
  dfcov::sim::Scenario scenario;
  if (!load_or_report(check_path, scenario)) return kExitBadInput;
  std::printf("%s: ok (%zu agents, %d x %d cells)\n", scenario.name.c_str(), scenario.agents.size(),
              scenario.grid.cols, scenario.grid.rows);
  return 0;
}
