// The whole in-process simulator on one scenario, timed (docs/benchmarks.md).
//
//   bench_in_process [SCENARIO] [--period-s T] [--steps N | --duration-s D]
//                    [--repetitions R] [--json] [--callgrind]
//
// Loads SCENARIO (default scenarios/effective_coverage.toml, relative to the current directory)
// with the project's own loader, optionally changes its period and length, and runs
// dfcov::sim::run_in_process on it: every controller, the message bus, the ideal plant, the
// ground truth and the metrics log, exactly as `dfsim run` does, but nothing is drawn or
// written. One team step is one tick of every agent plus everything the runner does around
// it; the wall time of a repetition is that of the whole run_in_process call, and the time per
// team step leaves out its set-up (building the team, reported as setup_s).
//
// The loader reads only files, so the overrides are applied to the loaded Scenario: period_s
// (and each agent's config.period_s, which the loader copied from it), duration_s = N·T, and
// log_every_steps = round(0.1 s / T) (at least 1), so the run logs its metrics every 0.1 s of
// simulated time whatever the period (the scenario's own 10 steps at 50 ms log every 0.5 s).
// task_map_times_s is cleared: its snapshots are for pictures, and none are drawn here.
//
// --callgrind: run once, and collect only the run_in_process call. Run it as
//   valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no bench_in_process --callgrind
// The run is bracketed with CALLGRIND_START_INSTRUMENTATION / CALLGRIND_STOP_INSTRUMENTATION
// (and collection toggled inside, as bench_controller.cpp does), and dumped once with the
// description "bench_in_process/steps:N". The dump includes the set-up, so Ir per team step is
// (Ir of N steps − Ir of 1 step) / (N − 1); scripts/bench-baseline.sh --callgrind does this.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "runner/in_process_runner.hpp"
#include "scenario/scenario.hpp"

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define DFCOV_BENCH_CALLGRIND 1
#endif
#endif

namespace {

struct Options {
  std::string scenario = "scenarios/effective_coverage.toml";
  double period_s = 0.0;    // 0: the scenario's
  std::int64_t steps = 0;   // 0: from duration_s
  double duration_s = 0.0;  // 0: the scenario's
  int repetitions = 1;
  bool json = false;
  bool callgrind = false;
};

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: bench_in_process [SCENARIO] [--period-s T] [--steps N | --duration-s D]\n"
               "                        [--repetitions R] [--json] [--callgrind]\n"
               "  SCENARIO        scenario file (default scenarios/effective_coverage.toml)\n"
               "  --period-s T    controller period and simulation step, s (default: the scenario's)\n"
               "  --steps N       team steps to run (duration N*T)\n"
               "  --duration-s D  simulated time, s (default: the scenario's)\n"
               "  --repetitions R runs; the median wall time is reported (default 1)\n"
               "  --json          print one JSON object instead of text\n"
               "  --callgrind     one run, bracketed for callgrind (run under valgrind --tool=callgrind\n"
               "                  --instr-atstart=no --collect-atstart=no)\n");
}

bool parse_double(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(out) && out > 0.0;
}

bool parse_int(const char* text, std::int64_t& out) {
  char* end = nullptr;
  const long long v = std::strtoll(text, &end, 10);
  out = v;
  return end != text && *end == '\0' && v > 0;
}

int bad_value(const std::string& flag) {
  std::fprintf(stderr, "bench_in_process: %s needs a positive number\n", flag.c_str());
  return 2;
}

// A JSON string literal (the scenario path).
std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}

// 0 on success, otherwise the exit code (2: bad usage; 3: --help printed).
int parse(int argc, char** argv, Options& o) {
  bool have_scenario = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    std::int64_t n = 0;
    if (arg == "-h" || arg == "--help") {
      usage(stdout);
      return 3;
    } else if (arg == "--json") {
      o.json = true;
    } else if (arg == "--callgrind") {
      o.callgrind = true;
    } else if (arg == "--period-s" && has_value) {
      if (!parse_double(argv[++i], o.period_s)) return bad_value(arg);
    } else if (arg == "--duration-s" && has_value) {
      if (!parse_double(argv[++i], o.duration_s)) return bad_value(arg);
    } else if (arg == "--steps" && has_value) {
      if (!parse_int(argv[++i], o.steps)) return bad_value(arg);
    } else if (arg == "--repetitions" && has_value) {
      if (!parse_int(argv[++i], n) || n > 1000) return bad_value(arg);
      o.repetitions = static_cast<int>(n);
    } else if (!arg.empty() && arg[0] != '-' && !have_scenario) {
      o.scenario = arg;
      have_scenario = true;
    } else {
      std::fprintf(stderr, "bench_in_process: bad argument '%s'\n", arg.c_str());
      return 2;
    }
  }
  if (o.steps > 0 && o.duration_s > 0.0) {
    std::fprintf(stderr, "bench_in_process: give --steps or --duration-s, not both\n");
    return 2;
  }
  return 0;
}

void apply_overrides(const Options& o, dfcov::sim::Scenario& s) {
  if (o.period_s > 0.0) {
    s.period_s = o.period_s;
    for (dfcov::sim::AgentSpec& agent : s.agents) agent.config.period_s = o.period_s;
  }
  if (o.steps > 0) s.duration_s = static_cast<double>(o.steps) * s.period_s;
  if (o.duration_s > 0.0) s.duration_s = o.duration_s;
  s.log_every_steps = std::max<std::int32_t>(1, static_cast<std::int32_t>(std::lround(0.1 / s.period_s)));
  s.task_map_times_s.clear();
}

// The logged ξ/ξ0 at t (the row within half a period of it), or NaN when the run did not log it.
double xi_norm_at(const dfcov::sim::RunLog& log, double t_s, double period_s) {
  for (const dfcov::sim::MetricsRow& row : log.metrics) {
    if (std::fabs(row.t_s - t_s) < 0.5 * period_s) return row.xi_norm;
  }
  return std::nan("");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// JSON: nine significant digits or null; text: four decimals or "-".
void print_number_or_null(double v, bool json) {
  if (!std::isfinite(v)) {
    std::printf(json ? "null" : "-");
  } else if (json) {
    std::printf("%.9g", v);
  } else {
    std::printf("%.4f", v);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const int parsed = parse(argc, argv, o);
  if (parsed == 3) return 0;
  if (parsed != 0) {
    usage(stderr);
    return 2;
  }
  if (o.callgrind) o.repetitions = 1;

  dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_file(o.scenario);
  for (const dfcov::sim::ScenarioError& e : load.errors) std::fprintf(stderr, "%s\n", e.to_string().c_str());
  if (!load.scenario) return 1;
  dfcov::sim::Scenario scenario = std::move(*load.scenario);
  apply_overrides(o, scenario);
  for (const dfcov::sim::AgentSpec& agent : scenario.agents) {
    const dfcov::Status s = dfcov::ctrl::validate(agent.config);
    if (!dfcov::is_ok(s)) {
      std::fprintf(stderr, "bench_in_process: agent %u refuses period %g s: %s\n",
                   static_cast<unsigned>(agent.config.id), scenario.period_s, dfcov::status_name(s));
      return 1;
    }
  }

  std::vector<double> walls;
  std::vector<double> setups;
  dfcov::sim::RunLog last;
  const std::string label = "bench_in_process/steps:" +
                            std::to_string(std::llround(scenario.duration_s / scenario.period_s));
  for (int r = 0; r < o.repetitions; ++r) {
#ifdef DFCOV_BENCH_CALLGRIND
    if (o.callgrind) {
      CALLGRIND_ZERO_STATS;
      CALLGRIND_START_INSTRUMENTATION;
      CALLGRIND_TOGGLE_COLLECT;
    }
#endif
    const auto start = std::chrono::steady_clock::now();
    dfcov::sim::InProcessResult result = dfcov::sim::run_in_process(scenario);
    const auto stop = std::chrono::steady_clock::now();
#ifdef DFCOV_BENCH_CALLGRIND
    if (o.callgrind) {
      CALLGRIND_TOGGLE_COLLECT;
      CALLGRIND_DUMP_STATS_AT(label.c_str());
      CALLGRIND_STOP_INSTRUMENTATION;
    }
#endif
    if (!result.error.empty()) {
      std::fprintf(stderr, "bench_in_process: %s\n", result.error.c_str());
      return 1;
    }
    walls.push_back(std::chrono::duration<double>(stop - start).count());
    setups.push_back(result.log.setup_wall_s);
    last = std::move(result.log);
  }
#ifndef DFCOV_BENCH_CALLGRIND
  if (o.callgrind) std::fprintf(stderr, "bench_in_process: built without valgrind/callgrind.h; nothing bracketed\n");
#endif

  const std::int64_t steps = last.steps;
  const double wall_s = median(walls);
  // A team step's cost is that of the steps: building the five controllers (their fixed-size
  // buffers are first touched then) is counted apart.
  std::vector<double> stepping;
  for (std::size_t i = 0; i < walls.size(); ++i) stepping.push_back(walls[i] - setups[i]);
  const double setup_s = median(setups);
  const double us_per_step = steps > 0 ? 1e6 * median(stepping) / static_cast<double>(steps) : 0.0;
  const double xi_final = last.metrics.empty() ? std::nan("") : last.metrics.back().xi_norm;
  const double xi_25 = xi_norm_at(last, 25.0, scenario.period_s);
  std::int64_t errors = 0;
  for (std::int64_t e : last.controller_errors) errors += e;

  if (o.json) {
    std::printf("{\"program\": \"bench_in_process\", \"scenario\": %s, \"agents\": %zu, \"steps\": %lld, "
                "\"period_s\": %.9g, \"simulated_s\": %.9g, \"log_every_steps\": %d, \"repetitions\": %d, "
                "\"wall_s\": %.6f, \"wall_s_all\": [",
                json_string(scenario.source_path).c_str(), scenario.agents.size(), static_cast<long long>(steps),
                scenario.period_s, last.simulated_s, scenario.log_every_steps, o.repetitions, wall_s);
    for (std::size_t i = 0; i < walls.size(); ++i) std::printf("%s%.6f", i == 0 ? "" : ", ", walls[i]);
    std::printf("], \"setup_s\": %.6f, \"us_per_step\": %.3f, \"xi_norm_final\": ", setup_s, us_per_step);
    print_number_or_null(xi_final, true);
    std::printf(", \"xi_norm_25s\": ");
    print_number_or_null(xi_25, true);
    std::printf(", \"controller_errors\": %lld, \"callgrind\": %s}\n", static_cast<long long>(errors),
                o.callgrind ? "true" : "false");
    return 0;
  }
  std::printf("scenario:        %s (%zu agents)\n", scenario.source_path.c_str(), scenario.agents.size());
  std::printf("steps:           %lld (period %g s, %g s simulated, metrics every %d steps)\n",
              static_cast<long long>(steps), scenario.period_s, last.simulated_s, scenario.log_every_steps);
  std::printf("repetitions:     %d%s\n", o.repetitions, o.callgrind ? " (callgrind)" : "");
  std::printf("wall time:       %.3f s (median)", wall_s);
  if (walls.size() > 1) {
    std::printf("; all:");
    for (double w : walls) std::printf(" %.3f", w);
  }
  std::printf("\nof which set-up: %.3f s (median; building the team)\n", setup_s);
  std::printf("per team step:   %.1f us (the steps only)\n", us_per_step);
  std::printf("xi/xi0 at 25 s:  ");
  print_number_or_null(xi_25, false);
  std::printf("\nxi/xi0 at end:   ");
  print_number_or_null(xi_final, false);
  std::printf("\ncontroller errors: %lld\n", static_cast<long long>(errors));
  return 0;
}
