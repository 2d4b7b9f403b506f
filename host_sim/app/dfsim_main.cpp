// dfsim: the host simulator's command line.
//   dfsim run SCENARIO --out DIR [--set KEY=VALUE]... [--mode in-process|processes] [--realtime] [--quiet]
//   dfsim check SCENARIO [--set KEY=VALUE]...
//   dfsim sweep SCENARIO --set KEY=V1,V2,... [--set ...] --out DIR [--jobs N] [--plot FIGURE]
//   dfsim compare RUN_DIR... --out DIR
// Process mode (docs/processes.md) needs one vcan interface per robot: without them dfsim
// runs itself again under scripts/run-with-vcan.sh (natively or in user-mode Linux).
#include <CLI/CLI.hpp>
#include <algorithm>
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
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_results.hpp"
#include "sweep/sweep_runner.hpp"
#include <filesystem>
#include <thread>
#if DFCOV_SIM_HAS_PROCESSES
#include <chrono>

#include "processes/can_runner.hpp"
#include "processes/process_runner.hpp"
#endif

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

// "KEY=VALUE" texts → overrides; false (and the reasons on stderr) when one is malformed.
bool parse_overrides(const std::vector<std::string>& texts, std::vector<dfcov::sim::ScenarioOverride>& out) {
  bool ok = true;
  for (const std::string& text : texts) {
    std::string error;
    if (const auto o = dfcov::sim::parse_override(text, error)) {
      out.push_back(*o);
    } else {
      std::cerr << "dfsim: --set " << error << '\n';
      ok = false;
    }
  }
  return ok;
}

bool load_or_report(const std::string& path, const std::vector<std::string>& set_texts,
                    dfcov::sim::Scenario& scenario) {
  std::vector<dfcov::sim::ScenarioOverride> overrides;
  if (!parse_overrides(set_texts, overrides)) return false;
  dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_file(path, overrides);
  for (const auto& e : load.errors) std::cerr << e.to_string() << '\n';
  if (!load.scenario) return false;
  scenario = std::move(*load.scenario);
  return true;
}

struct RunOptions {
  std::vector<std::string> set_texts;  // --set KEY=VALUE
  std::string mode = "in-process";
  std::string actuation = "drives";
  bool quiet = false;
  bool realtime = false;
  std::string agent_executable;
  std::int64_t domain_id = -1;
  double step_timeout_s = 2.0;
  double join_timeout_s = 30.0;
  bool step_timeout_given = false;
  bool join_timeout_given = false;
  std::string secure_pki_dir;  // --secure: DDS Security with this PKI (docs/security.md)
  std::string secure_config;   // --secure-config: the template instead of the build's
  std::string netns_prefix;    // --netns-prefix: agent i in network namespace <prefix><i>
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
  if (!load_or_report(path, options.set_texts, scenario)) return kExitBadInput;
  if (!options.secure_pki_dir.empty() && options.mode != "processes") {
    std::cerr << "dfsim: --secure protects DDS, which only --mode processes uses\n";
    return kExitBadInput;
  }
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
    const bool ideal = options.actuation == "ideal";
    if (!options.netns_prefix.empty() && !ideal) {
      std::cerr << "dfsim: --netns-prefix needs --actuation ideal (the drives' vcan buses stay in this namespace)\n";
      return kExitBadInput;
    }
    std::string prefix = ideal ? std::string() : dfcov::sim::vcan_prefix_from_environment();
    if (prefix.empty() && !ideal) {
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
    p.ideal_actuation = ideal;
    p.domain_id = options.domain_id;
    p.realtime = options.realtime;
    p.netns_prefix = options.netns_prefix;
    p.secure_pki_dir = options.secure_pki_dir;
    p.secure_config = options.secure_config;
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
    // The report again, now that summary.json holds the robots' health.
    if (const std::string e = dfcov::sim::write_html_report(scenario, result.log, out_dir); !e.empty()) {
      std::cerr << "dfsim: " << e << '\n';
      return kExitRunFailed;
    }
    long peak_kb = 0;
    for (const auto& a : processes.agents) peak_kb = std::max(peak_kb, a.peak_rss_kb);
    std::printf("%s: dfagent peak RSS %ld kB (largest of %zu agents)\n", scenario.name.c_str(), peak_kb,
                processes.agents.size());
    // Two periods behind: the robots' commands ran noticeably longer than they meant.
    if (processes.realtime_lag_max_s > 2.0 * scenario.period_s) {
      std::fprintf(stderr,
                   "dfsim: warning: the world fell up to %.2f s behind the wall clock; each robot's latest command "
                   "was applied for longer than it meant, so this run does not describe real robots "
                   "(docs/processes.md, \"Real-time mode\")\n",
                   processes.realtime_lag_max_s);
    }
  }
#endif
  const auto& last = result.log.metrics.back();
  std::printf("%s: %lld steps in %.2f s wall; xi/xi0 = %.4f, min pair distance %.3f m, collisions %d\n",
              scenario.name.c_str(), static_cast<long long>(result.log.steps), result.log.wall_time_s,
              last.xi_norm, last.truth.min_pair_distance_m, last.truth.collisions);
  std::printf("%s: outputs in %s\n", scenario.name.c_str(), out_dir.c_str());
  return 0;
}

struct SweepOptions {
  std::vector<std::string> axis_texts;  // --set KEY=V1,V2,...
  std::string out_dir;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string plot_figure = "final.xi_norm";
  std::string mode = "in-process";
  std::string actuation = "drives";
};

int sweep(const std::string& path, const SweepOptions& options) {
  std::vector<dfcov::sim::SweepAxis> axes;
  for (const std::string& text : options.axis_texts) {
    std::string error;
    if (const auto axis = dfcov::sim::parse_sweep_axis(text, error)) {
      axes.push_back(*axis);
    } else {
      std::cerr << "dfsim sweep: --set " << error << '\n';
      return kExitBadInput;
    }
  }
  const dfcov::sim::SweepPlan plan = dfcov::sim::plan_sweep(path, axes, options.out_dir);
  if (!plan.errors.empty()) {
    for (const std::string& e : plan.errors) std::cerr << e << '\n';
    std::cerr << "dfsim sweep: nothing was run\n";
    return kExitBadInput;
  }
  std::error_code ec;
  dfcov::sim::SweepRunOptions run_options;
  run_options.dfsim_executable = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    std::cerr << "dfsim sweep: cannot find this program's own path: " << ec.message() << '\n';
    return kExitRunFailed;
  }
  run_options.jobs = options.jobs;
  run_options.run_flags = {"--mode", options.mode};
  if (options.mode == "processes") run_options.run_flags.insert(run_options.run_flags.end(), {"--actuation", options.actuation});
  std::fprintf(stderr, "dfsim sweep: %zu runs of %s, %d at a time, into %s\n", plan.runs.size(), path.c_str(),
               options.jobs, options.out_dir.c_str());
  const std::vector<int> status = dfcov::sim::run_sweep(
      plan, run_options, [&](std::size_t run, int code, std::size_t finished) {
        std::fprintf(stderr, "[%zu/%zu] %s (%s): %s\n", finished, plan.runs.size(), plan.runs[run].folder.c_str(),
                     dfcov::sim::overrides_text(plan.runs[run].overrides).c_str(),
                     code == 0 ? "ok" : ("failed with status " + std::to_string(code) + ", see log.txt").c_str());
      });
  std::string error;
  const dfcov::sim::SweepTable table = dfcov::sim::collect_sweep_figures(plan, error);
  const std::string csv = options.out_dir + "/results.csv";
  const std::string png = options.out_dir + "/sweep.png";
  if (error.empty()) error = dfcov::sim::write_sweep_csv(plan, status, table, csv);
  if (error.empty()) error = dfcov::sim::write_sweep_picture(plan, table, options.plot_figure, png);
  if (!error.empty()) {
    std::cerr << "dfsim sweep: " << error << '\n';
    return kExitRunFailed;
  }
  std::printf("%s\n%s\n", csv.c_str(), png.c_str());
  const auto failed = std::count_if(status.begin(), status.end(), [](int s) { return s != 0; });
  if (failed > 0) {
    std::cerr << "dfsim sweep: " << failed << " of " << status.size() << " runs failed\n";
    return kExitRunFailed;
  }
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
  run_cmd->add_option("--set", options.set_texts, "KEY=VALUE: change one scenario key (repeatable), e.g. task.decay_rate_per_s=-0.05");
  run_cmd->add_option("--mode", options.mode, "in-process (default) or processes (one dfagent per robot)")
      ->check(CLI::IsMember({"in-process", "processes"}));
  run_cmd->add_option("--actuation", options.actuation,
                      "processes: drives (emulated ODrives on vcan) or ideal (no CAN; runs natively)")
      ->check(CLI::IsMember({"drives", "ideal"}));
  run_cmd->add_flag("--quiet", options.quiet, "no progress line");
  run_cmd->add_flag("--realtime", options.realtime, "processes: wall-clock pace, agents on their own timers");
  run_cmd->add_option("--agent", options.agent_executable, "processes: the agent program (default: dfagent next to dfsim)");
  run_cmd->add_option("--domain-id", options.domain_id, "processes: DDS domain (default: one of 1..99 that no other run on this machine holds)");
  run_cmd->add_option("--secure", options.secure_pki_dir,
                      "processes: DDS Security with this PKI folder (scripts/make-test-pki.sh, docs/security.md)");
  run_cmd->add_option("--secure-config", options.secure_config,
                      "processes, with --secure: Cyclone configuration template (default: config/cyclonedds-secure.xml)");
  run_cmd->add_option("--netns-prefix", options.netns_prefix,
                      "processes, ideal actuation: agent i runs in network namespace <prefix><i> (scripts/netns-team.sh)");
  run_cmd->add_option("--step-timeout-s", options.step_timeout_s, "processes: wall-clock limit for a StepDone");
  run_cmd->add_option("--join-timeout-s", options.join_timeout_s,
                      "processes: wall-clock limit for every agent to be ready");

  std::string check_path;
  std::vector<std::string> check_sets;
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scenario file and exit");
  check_cmd->add_option("scenario", check_path, "scenario file (TOML)")->required();
  check_cmd->add_option("--set", check_sets, "KEY=VALUE: change one scenario key (repeatable)");

  std::string sweep_path;
  SweepOptions sweep_options;
  CLI::App* sweep_cmd = app.add_subcommand("sweep", "run a scenario for every combination of key values");
  sweep_cmd->add_option("scenario", sweep_path, "scenario file (TOML)")->required();
  sweep_cmd->add_option("--set", sweep_options.axis_texts, "KEY=V1,V2,...: one axis of the sweep (repeatable)")
      ->required();
  sweep_cmd->add_option("--out", sweep_options.out_dir, "folder for results.csv, sweep.png and run_NNN/")->required();
  sweep_cmd->add_option("--jobs", sweep_options.jobs, "runs at once (default: the number of CPUs)")
      ->check(CLI::Range(1, 256));
  sweep_cmd->add_option("--plot", sweep_options.plot_figure, "summary.json figure drawn in sweep.png");
  sweep_cmd->add_option("--mode", sweep_options.mode, "in-process or processes, for every run")
      ->check(CLI::IsMember({"in-process", "processes"}));
  sweep_cmd->add_option("--actuation", sweep_options.actuation, "processes: drives or ideal, for every run")
      ->check(CLI::IsMember({"drives", "ideal"}));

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
  if (*sweep_cmd) return sweep(sweep_path, sweep_options);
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
  if (!load_or_report(check_path, check_sets, scenario)) return kExitBadInput;
  std::printf("%s: ok (%zu agents, %d x %d cells)\n", scenario.name.c_str(), scenario.agents.size(),
              scenario.grid.cols, scenario.grid.rows);
  return 0;
}
