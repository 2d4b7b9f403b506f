#include "processes/process_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <unistd.h>

#include "dfcov/agent/agent_settings.hpp"
#include "dfcov/agent/consensus_rounds.hpp"
#include "dfcov/agent/scan_conversions.hpp"
#include "dfcov/dds/domain_claim.hpp"
#include "dfcov/runtime/monotonic_clock.hpp"
#include "processes/agent_file.hpp"
#include "processes/agent_process.hpp"
#include "processes/connectivity_watch.hpp"
#include "processes/mission_message.hpp"
#include "processes/robot_plant.hpp"
#include "processes/secure_setup.hpp"
#include "processes/world_link.hpp"
#include "scenario/file_text.hpp"
#include "runner/step_recorder.hpp"
#include "world/obstacle_world.hpp"
#include "world/plant.hpp"
#include "world/proximity_sensor.hpp"

namespace dfcov::sim {

namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::uint16_t> agent_ids_of(const Scenario& scenario) {
  std::vector<std::uint16_t> ids;
  for (const AgentSpec& spec : scenario.agents) ids.push_back(spec.config.id);
  return ids;
}

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

// Restores the previous handlers however the run ends.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = 0;
    old_int_ = std::signal(SIGINT, on_interrupt);
    old_term_ = std::signal(SIGTERM, on_interrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

// The longest the world sleeps on its link before it looks at its processes and deadlines
// (each look a system call, dear under user-mode Linux).
constexpr std::int64_t kLookEvery_ns = 20'000'000;

// A consensus round is waited for at most this share of the step's limit. States are best
// effort: a lost one must cost a bounded wait, not the agent's life (StepDone decides that).
constexpr double kRoundWaitShareOfStep = 0.25;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct WorldAgent {
  std::uint16_t id = 0;
  std::unique_ptr<RobotPlant> plant;  // null with ideal actuation
  // Ideal actuation: the command of the agent's latest StepDone, held for the period.
  Pose ideal_pose{};
  ctrl::Command ideal_command{};
  std::int64_t ideal_command_step = -1;
  // E_i = ∫ uᵀRu dt of the commands the agent sent: the price of its latest StepDone, held for
  // the period, as the in-process runner does.
  double energy = 0.0;
  double step_power = 0.0;
  std::unique_ptr<AgentProcess> process;
  std::string mode = "stopped";  // until its first AgentStatus
  std::int64_t last_step_done = -1;
  bool described = false;
  bool killed_by_fault = false;
  AgentOutcome outcome;

  const Pose& pose() const { return plant ? plant->pose() : ideal_pose; }
};

struct Retask {
  double at_s = 0.0;
  ctrl::Mission mission{};
  std::vector<float> raster;
  bool done = false;
};

// The command a StepDone carries; an unknown dynamics byte keeps the robot's own kind and stops.
ctrl::Command ideal_command_of(const dfcov_msg_StepDone& done, ctrl::DynamicsKind dynamics) {
  if (done.command_dynamics != static_cast<std::uint8_t>(dynamics)) return ctrl::Command::stop(dynamics);
  ctrl::Command c = ctrl::Command::stop(dynamics);
  c.velocity_mps = Vec2(done.command_vx_mps, done.command_vy_mps);
  c.forward_mps = done.command_forward_mps;
  c.turn_radps = done.command_turn_radps;
  if (!c.velocity_mps.allFinite() || !std::isfinite(c.forward_mps) || !std::isfinite(c.turn_radps)) {
    return ctrl::Command::stop(dynamics);
  }
  return c;
}

// Ties the agents to this run's SimClock (docs/time-base.md): positive and within TOML's
// integers, so the agent file can carry it.
std::uint64_t draw_run_id() {
  std::random_device device;
  const std::uint64_t bits = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  const std::uint64_t id = bits & 0x7fffffffffffffffULL;
  return id == 0 ? 1 : id;
}

const char* mode_octet_name(std::uint8_t mode) {
  return mode <= static_cast<std::uint8_t>(ctrl::Mode::idle) ? ctrl::mode_name(static_cast<ctrl::Mode>(mode))
                                                              : "unknown";
}

class World {
 public:
  World(const Scenario& scenario, const ProcessRunOptions& options, ProcessResult& result)
      : scenario_(scenario),
        options_(options),
        result_(result),
        log_(result.log),
        obstacle_world_(scenario.obstacles, scenario.grid.bounds()) {}
  ~World() { stop_all(); }

  std::string run(const ProgressFn& progress);

 private:
  std::string prepare();
  std::string publish_mission(std::uint32_t mission_id, const ctrl::Mission& mission, const std::vector<float>& raster);
  std::string join();
  void mark_dead(WorldAgent& agent, double t_s);
  void take_agent_messages();
  void wait_steps(std::int64_t step, double t_s);
  void publish_scans(double t_s);
  void run_rounds(std::int64_t step, double t_s);
  void wait_round(double round_time_s);
  void apply_events(double t_s);
  void record(std::int64_t step, double t_s);
  void finish_agent(WorldAgent& agent);
  void stop_all();

  const Scenario& scenario_;
  const ProcessRunOptions& options_;
  ProcessResult& result_;
  RunLog& log_;
  WorldLink link_;
  std::vector<WorldAgent> agents_;
  std::map<std::uint16_t, std::size_t> index_of_;
  std::vector<Retask> retasks_;
  std::vector<bool> fault_done_;
  std::unique_ptr<StepRecorder> recorder_;
  std::vector<TrueAgentState> states_;
  ConnectivityWatch connectivity_;
  std::int32_t rounds_ = 1;  // consensus rounds per period, the team's (process_mode_refusal)
  ctrl::Mission mission_{};
  std::vector<float> raster_;
  std::uint32_t mission_id_ = 1;
  // Without --domain-id: the run's own domain, held until the agents are stopped.
  std::optional<dds::DomainClaim> domain_claim_;
  // The obstacles exist only here; each agent learns of them through its own sensor, which
  // the world plays from the true pose (scenario order, as agents_).
  ObstacleWorld obstacle_world_;
  std::vector<ProximitySensor> sensors_;
  dfcov_msg_ProximityScan scan_msg_{};
};

std::string World::prepare() {
  if (options_.domain_id < 0) domain_claim_.emplace("/tmp/dfcov-domain-", 1U, 99U, static_cast<std::uint32_t>(getpid()));
  const std::uint32_t domain =
      options_.domain_id >= 0 ? static_cast<std::uint32_t>(options_.domain_id) : domain_claim_->domain();
  result_.domain_id = domain;
  std::error_code ec;
  std::filesystem::create_directories(options_.out_dir + "/agents", ec);
  if (ec) return "cannot create " + options_.out_dir + "/agents: " + ec.message();
  const std::string executable =
      options_.agent_executable.empty() ? default_agent_executable() : options_.agent_executable;
  if (access(executable.c_str(), X_OK) != 0) return "no agent executable at " + executable;

  if (const std::string e = process_mode_refusal(scenario_); !e.empty()) return e;
  if (options_.ideal_actuation) {
    for (const AgentSpec& spec : scenario_.agents) {
      if (!ctrl::is_second_order(spec.config.dynamics)) continue;
      return "agent " + std::to_string(spec.config.id) +
             ": ideal actuation runs first-order robots only (StepDone carries velocities, not the force and torque "
             "of a robot with mass); use --actuation drives";
    }
  }
  result_.run_id = draw_run_id();
  if (const std::string e = link_.start(domain, result_.run_id, agent_ids_of(scenario_)); !e.empty()) return e;
  mission_ = scenario_.mission;
  raster_ = scenario_.density_raster;
  if (const std::string e = publish_mission(mission_id_, mission_, raster_); !e.empty()) return e;

  for (std::size_t i = 0; i < scenario_.agents.size(); ++i) {
    const AgentSpec& spec = scenario_.agents[i];
    WorldAgent agent;
    agent.id = spec.config.id;
    agent.outcome.id = spec.config.id;
    AgentFileOptions file;
    file.can_interface = options_.ideal_actuation ? std::string() : options_.can_prefix + std::to_string(i);
    file.domain_id = domain;
    file.realtime = options_.realtime;
    file.run_id = result_.run_id;
    const std::string path = agent_file_path(options_.out_dir, spec.config.id);
    if (const std::string e = scenario_read::write_file_text(path, agent_file_text(scenario_, spec, file)); !e.empty()) return e;

    if (options_.ideal_actuation) {
      agent.ideal_pose = spec.start;
      agent.ideal_command = ctrl::Command::stop(spec.config.dynamics);
    } else {
      RobotPlantConfig plant;
      plant.interface_name = file.can_interface;
      plant.geometry = base_geometry_for(spec.config.dynamics);
      plant.max_wheel_revps = max_wheel_revps_for(spec);
      plant.start = spec.start;
      if (ctrl::is_second_order(spec.config.dynamics)) {
        // The same wheel torque limit as the agent file's; the true body is the scenario's plant.
        plant.torque_mode = true;
        plant.dynamics = spec.config.dynamics;
        plant.plant = spec.plant;
        plant.start_velocity = spec.start_velocity;
        plant.max_wheel_torque_nm = max_wheel_torque_nm_for(spec);
      }
      agent.plant = std::make_unique<RobotPlant>();
      if (const std::string e = agent.plant->open(plant); !e.empty()) return "agent " + std::to_string(agent.id) + ": " + e;
    }

    agent.process = std::make_unique<AgentProcess>();
    const std::string log_path = options_.out_dir + "/agents/agent_" + std::to_string(agent.id) + ".log";
    std::vector<std::string> env;
    if (!options_.secure_pki_dir.empty()) env.push_back(agent_identity_env(agent.id));
    const std::string netns = options_.netns_prefix.empty() ? std::string() : options_.netns_prefix + std::to_string(i);
    if (const std::string e = agent.process->start(executable, {"--config", path}, log_path, env, netns); !e.empty()) {
      return "agent " + std::to_string(agent.id) + ": " + e;
    }
    sensors_.emplace_back(spec.sensor, spec.config.id, obstacle_world_);
    index_of_[agent.id] = agents_.size();
    connectivity_.add_agent(agent.id, spec.config.connectivity);
    agents_.push_back(std::move(agent));
  }
  if (!scenario_.agents.empty()) rounds_ = agent::consensus_rounds(scenario_.agents.front().config.connectivity);
  for (const RetaskSpec& r : scenario_.retasks) retasks_.push_back({r.at_s, retask_mission(scenario_, r), r.raster, false});
  fault_done_.assign(scenario_.faults.size(), false);
  return {};
}

std::string World::publish_mission(std::uint32_t mission_id, const ctrl::Mission& mission,
                                   const std::vector<float>& density) {
  const MissionMessages messages = mission_messages(mission_id, scenario_, mission, density);
  // The tiles first: an agent that has the mission then finds its raster complete.
  if (messages.mission.density_tile_count > 0) {
    for (const dfcov_msg_DensityTile& tile : messages.tiles) {
      if (!link_.publish_density_tile(tile)) return "DensityTile not written";
    }
    if (!link_.flush(dds::Topic::density_tile)) return "DensityTile not written";
  }
  if (!link_.publish_mission(messages.mission) || !link_.flush(dds::Topic::mission)) {
    return "Mission not written";
  }
  return {};
}

void World::mark_dead(WorldAgent& agent, double t_s) {
  if (agent.outcome.dead) return;
  agent.outcome.dead = true;
  agent.outcome.dead_at_s = t_s;
  agent.mode = "dead";
}

void World::take_agent_messages() {
  dds::DdsLink& link = link_.link();
  dfcov_msg_StepDone done{};
  while (link.take(done)) {
    const auto it = index_of_.find(done.agent_id);
    if (it == index_of_.end()) continue;
    WorldAgent& a = agents_[it->second];
    const auto step = static_cast<std::int64_t>(done.step);
    a.last_step_done = std::max<std::int64_t>(a.last_step_done, step);
    if (step > a.ideal_command_step && !a.outcome.dead) {
      a.ideal_command_step = step;
      a.ideal_command = ideal_command_of(done, a.ideal_command.dynamics);
      a.step_power = std::isfinite(done.input_power) && done.input_power >= 0.0 ? done.input_power : 0.0;
    }
  }
  dfcov_msg_AgentDescriptor descriptor{};
  while (link.take(descriptor)) {
    const auto it = index_of_.find(descriptor.agent_id);
    if (it != index_of_.end()) agents_[it->second].described = true;
  }
  dfcov_msg_AgentStatus status{};
  while (link.take(status)) {
    const auto it = index_of_.find(status.agent_id);
    if (it == index_of_.end()) continue;
    log_.controller_errors[it->second] = status.controller_errors;
    // The mode as the status tells it, which the agent sends in the same tick as its pose: the
    // world reads no AgentPose (5 datagrams a step fewer with the thesis team).
    if (!agents_[it->second].outcome.dead) agents_[it->second].mode = mode_octet_name(status.mode);
    AgentOutcome& outcome = agents_[it->second].outcome;
    outcome.scans_used = status.scans_used;
    outcome.loop_overruns = status.loop_overruns;
    outcome.worst_cycle_us = status.worst_cycle_us;
    outcome.rejected_samples = status.rejected_samples;
    outcome.faults = status.faults;
  }
  dfcov_msg_ConnectivityState state{};
  while (link.take(state)) connectivity_.take(state);
}

std::string World::join() {
  dds::DdsLink& link = link_.link();
  const auto start = Clock::now();
  for (;;) {
    const std::uint64_t seen = link.arrivals();
    take_agent_messages();
    bool all_ready = true;
    for (WorldAgent& a : agents_) {
      if (!a.process->alive()) {
        return "agent " + std::to_string(a.id) + " exited during the join (see its log in " + options_.out_dir +
               "/agents)";
      }
      // A real-time agent may never say StepDone: its descriptor says it is there.
      all_ready = all_ready && (a.last_step_done >= 0 || (options_.realtime && a.described));
    }
    if (all_ready) return {};
    if (g_interrupted != 0) return "interrupted";
    if (seconds_since(start) > options_.join_timeout_s) {
      std::string missing;
      for (const WorldAgent& a : agents_) {
        if (a.last_step_done < 0) missing += " " + std::to_string(a.id);
      }
      // An agent is ready once it has its mission and has heard every other agent (docs/agent.md,
      // "Waiting for the team"); its log's end line says how many it knew.
      return "agents not ready after " + std::to_string(options_.join_timeout_s) + " s:" + missing +
             " (each waits for its mission and for every other agent's descriptor; see " + options_.out_dir +
             "/agents)";
    }
    (void)link.wait_arrival(seen, kLookEvery_ns);
  }
}

void World::wait_steps(std::int64_t step, double t_s) {
  // Blocks on the link between looks; a look that found no progress for kLookEvery_ns (or
  // every 64th) checks the processes and the step's deadline.
  dds::DdsLink& link = link_.link();
  const auto start = Clock::now();
  for (std::int64_t looks = 0;; ++looks) {
    const std::uint64_t seen = link.arrivals();
    take_agent_messages();
    bool all_done = true;
    for (WorldAgent& a : agents_) all_done = all_done && (a.outcome.dead || a.last_step_done >= step);
    if (all_done || g_interrupted != 0) return;
    const bool quiet = !link.wait_arrival(seen, kLookEvery_ns);
    if (!quiet && looks % 64 != 63) continue;
    for (WorldAgent& a : agents_) {
      // A process that is gone will never answer.
      if (!a.outcome.dead && a.last_step_done < step && !a.process->alive()) mark_dead(a, t_s);
    }
    if (seconds_since(start) <= options_.step_timeout_s) continue;
    for (WorldAgent& a : agents_) {
      if (a.outcome.dead || a.last_step_done >= step) continue;
      // Dead means dead: a late agent would otherwise go on driving without the world
      // waiting for it. Its drives' watchdogs then stop its wheels, as for a crash.
      a.outcome.peak_rss_kb = std::max(a.outcome.peak_rss_kb, a.process->peak_rss_kb());
      a.process->kill_now();
      mark_dead(a, t_s);
    }
    return;
  }
}

// Each live robot's sweep when its sensor is due, from its true pose at t_s: in the same round
// as the step's MocapPose, so it reaches the agent before the clock that ticks it.
void World::publish_scans(double t_s) {
  if (obstacle_world_.size() == 0) return;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    WorldAgent& a = agents_[i];
    if (a.outcome.dead || !sensors_[i].scan_due(t_s)) continue;
    agent::to_msg(sensors_[i].scan(a.pose(), t_s), scan_msg_);
    if (link_.publish_scan(scan_msg_)) ++a.outcome.scans_sent;
  }
}

// Rounds 1 .. R − 1 of the step (round 0 ran in the agents' ticks). The world is the rounds'
// barrier: it announces round r only when it holds every live agent's state of round r − 1.
// Most agents then hold them too, but DDS orders samples per writer, not across writers, so a
// neighbour's state can reach an agent after the world's clock: that round uses the
// neighbour's state one round older (the agent counts it, consensus_states_late), and the
// rounds are not bit-for-bit those of another run.
void World::run_rounds(std::int64_t step, double t_s) {
  const double period_s = scenario_.period_s;
  for (std::int32_t r = 1; r < rounds_ && g_interrupted == 0; ++r) {
    (void)link_.publish_clock(static_cast<std::uint64_t>(step), t_s, period_s, static_cast<std::uint8_t>(r));
    wait_round(agent::consensus_round_time_s(t_s, period_s, rounds_, r));
  }
}

void World::wait_round(double round_time_s) {
  dds::DdsLink& link = link_.link();
  const auto start = Clock::now();
  for (;;) {
    const std::uint64_t seen = link.arrivals();
    take_agent_messages();
    bool all_in = true;
    for (const WorldAgent& a : agents_) all_in = all_in && (a.outcome.dead || connectivity_.has_round(a.id, round_time_s));
    if (all_in || g_interrupted != 0) return;
    if (seconds_since(start) > kRoundWaitShareOfStep * options_.step_timeout_s) {
      for (const WorldAgent& a : agents_) {
        if (!a.outcome.dead && !connectivity_.has_round(a.id, round_time_s)) connectivity_.count_missed_round(a.id);
      }
      return;
    }
    (void)link.wait_arrival(seen, kLookEvery_ns);
  }
}

void World::apply_events(double t_s) {
  for (std::size_t f = 0; f < scenario_.faults.size(); ++f) {
    const FaultSpec& fault = scenario_.faults[f];
    if (fault_done_[f] || fault.kind != FaultKind::agent_stops || t_s + 1e-9 < fault.at_s) continue;
    fault_done_[f] = true;
    const auto it = index_of_.find(fault.agent_id);
    if (it == index_of_.end()) continue;
    WorldAgent& a = agents_[it->second];
    a.outcome.peak_rss_kb = std::max(a.outcome.peak_rss_kb, a.process->peak_rss_kb());
    a.process->kill_now();
    a.outcome.killed = true;
    mark_dead(a, t_s);
  }
  for (Retask& r : retasks_) {
    if (r.done || t_s + 1e-9 < r.at_s) continue;
    r.done = true;
    mission_ = r.mission;
    raster_ = r.raster;
    ++mission_id_;
    (void)publish_mission(mission_id_, mission_, raster_);
    recorder_->retask(mission_, raster_);
  }
}

void World::record(std::int64_t step, double t_s) {
  states_.resize(agents_.size());
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const WorldAgent& a = agents_[i];
    // A dead agent's last estimate is not its estimate now.
    const double lambda2 = a.outcome.dead ? std::numeric_limits<double>::quiet_NaN() : connectivity_.lambda2_estimate(a.id);
    states_[i] = {a.pose(), !a.outcome.dead, a.mode, lambda2, a.energy};
  }
  recorder_->record(step, t_s, states_);
}

void World::finish_agent(WorldAgent& a) {
  a.outcome.peak_rss_kb = std::max(a.outcome.peak_rss_kb, a.process->peak_rss_kb());
  a.process->stop();
  a.outcome.exit_status = a.process->exit_status();
  a.outcome.steps_done = std::max<std::int64_t>(0, a.last_step_done);
  a.outcome.connectivity_states = connectivity_.states(a.id);
  a.outcome.consensus_rounds_missed = connectivity_.missed_rounds(a.id);
  a.outcome.lambda2_estimate = connectivity_.lambda2_estimate(a.id);
  if (!a.plant) return;
  const DriveBank& bank = a.plant->drives();
  for (std::size_t k = 0; k < bank.axis_count(); ++k) {
    a.outcome.axis_errors.push_back(bank.axis(k).axis_error());
    a.outcome.axis_states.push_back(bank.axis(k).axis_state());
    a.outcome.watchdog_trips += bank.axis(k).counters().watchdog_trips;
    a.outcome.axis_control_modes.push_back(bank.axis(k).control_mode());
    a.outcome.axis_torque_control_s.push_back(a.plant->torque_control_s(k));
  }
  a.outcome.torque_mode = a.plant->torque_mode();
  a.outcome.peak_wheel_torque_nm = a.plant->peak_wheel_torque_nm();
}

void World::stop_all() {
  for (WorldAgent& a : agents_) {
    if (a.process) a.process->stop();
  }
  link_.stop();
}

std::string World::run(const ProgressFn& progress) {
  const auto wall_start = Clock::now();
  log_.mode = "processes";
  log_.inside_view = false;
  // Every StepDone carries its tick's price; a real-time run has no StepDone.
  log_.energy_known = !options_.realtime;
  log_.agent_ids = agent_ids_of(scenario_);
  log_.controller_errors.assign(scenario_.agents.size(), 0);
  recorder_ = std::make_unique<StepRecorder>(scenario_, log_);

  if (const std::string e = prepare(); !e.empty()) return e;
  if (const std::string e = join(); !e.empty()) return e;
  if (options_.realtime) result_.realtime_lag_max_s = 0.0;

  const double period_s = scenario_.period_s;
  const std::int64_t total_steps = step_of(scenario_.duration_s, period_s);
  const auto loop_start = Clock::now();
  // The agents' own clock (dfagent's timer and stamps), read where the run's time is 0.
  if (options_.realtime) link_.set_monotonic_epoch_ns(runtime::monotonic_now_ns());
  for (std::int64_t step = 0; step <= total_steps; ++step) {
    if (g_interrupted != 0) return "interrupted";
    const double t_s = static_cast<double>(step) * period_s;
    if (step > 0) {
      apply_events(t_s);
      // 1. The world speaks: every live robot's true pose and due sweep, then the clock, in one
      // round.
      link_.link().hold_wakes();
      for (WorldAgent& a : agents_) {
        if (a.outcome.dead) continue;
        const Pose& p = a.pose();
        (void)link_.publish_mocap({a.id, t_s, p.x_m, p.y_m, p.theta_rad});
      }
      publish_scans(t_s);
      (void)link_.publish_clock(static_cast<std::uint64_t>(step), t_s, period_s, 0);
      link_.link().release_wakes();
      // 2. The agents tick (lockstep), or the world just keeps the wall-clock pace.
      if (options_.realtime) {
        const auto due = loop_start + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(t_s + period_s));
        const double lag_s = std::chrono::duration<double>(Clock::now() - due).count();
        result_.realtime_lag_max_s = std::fmax(result_.realtime_lag_max_s, lag_s > 0.0 ? lag_s : 0.0);
        std::this_thread::sleep_until(due);
        take_agent_messages();
        for (WorldAgent& a : agents_) {
          if (!a.outcome.dead && !a.process->alive()) mark_dead(a, t_s);
        }
      } else {
        wait_steps(step, t_s);
        run_rounds(step, t_s);
      }
      // 3. Their set-points reach the drives at t_k.
      for (WorldAgent& a : agents_) {
        if (a.plant) a.plant->receive_commands(t_s);
      }
    }
    record(step, t_s);
    if (step == total_steps) break;
    for (WorldAgent& a : agents_) {
      a.energy += a.step_power * period_s;
      a.step_power = 0.0;
      if (a.plant) {
        a.plant->advance(t_s + period_s);
      } else if (!a.outcome.dead && step > 0) {
        // A dead agent has no drives to coast on: it stands where it died.
        a.ideal_pose = integrate_pose(a.ideal_pose, a.ideal_command, period_s);
      }
    }
    if (progress) progress(t_s + period_s, scenario_.duration_s);
  }

  result_.world_wrong_partition = link_.link().wrong_partition();
  result_.world_id_conflicts = link_.link().id_conflicts();
  for (WorldAgent& a : agents_) {
    finish_agent(a);
    result_.agents.push_back(a.outcome);
  }
  log_.steps = total_steps;
  log_.simulated_s = static_cast<double>(total_steps) * period_s;
  log_.wall_time_s = seconds_since(wall_start);
  return {};
}

}  // namespace

std::string process_mode_refusal(const Scenario& scenario) {
  if (scenario.comms.tiles_per_tick > agent::kMaxTilesPerTick) {
    return "comms.tiles_per_tick = " + std::to_string(scenario.comms.tiles_per_tick) + ": a dfagent sends at most " +
           std::to_string(agent::kMaxTilesPerTick) + " tiles per tick (docs/processes.md)";
  }
  // The Mission carries one set of gains for the team: a scenario that gives agents different
  // ones cannot run this way (yet) and must not run with the first agent's silently.
  for (const AgentSpec& spec : scenario.agents) {
    const ctrl::Gains& g = spec.config.gains;
    const ctrl::Gains& first = scenario.agents.front().config.gains;
    if (g.coverage != first.coverage || g.collision != first.collision || g.waypoint != first.waypoint) {
      return "agent " + std::to_string(spec.config.id) + " has gains other than agent " +
             std::to_string(scenario.agents.front().config.id) +
             "'s: process mode sends one set of gains with the Mission (docs/processes.md)";
    }
    // The world drives the team's consensus rounds in lockstep, so the team has one count.
    const ctrl::ConnectivityParams& c = spec.config.connectivity;
    const ctrl::ConnectivityParams& first_c = scenario.agents.front().config.connectivity;
    if (agent::consensus_rounds(c) != agent::consensus_rounds(first_c) || c.enabled != first_c.enabled) {
      return "agent " + std::to_string(spec.config.id) + " has connectivity control other than agent " +
             std::to_string(scenario.agents.front().config.id) +
             "'s: in process mode the simulator paces one set of consensus rounds for the team (docs/processes.md)";
    }
  }
  return {};
}

std::string default_agent_executable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "dfagent";
  return (self.parent_path() / "dfagent").string();
}

ProcessResult run_processes(const Scenario& scenario, const ProcessRunOptions& options, const ProgressFn& progress) {
  ProcessResult result;
  result.ideal_actuation = options.ideal_actuation;
  InterruptGuard interrupts;
  result.secure = !options.secure_pki_dir.empty();
  if (result.secure) {
    std::string e = check_pki(options.secure_pki_dir, agent_ids_of(scenario));
    if (e.empty()) {
      e = enter_secure_mode(options.secure_pki_dir,
                            options.secure_config.empty() ? default_secure_config() : options.secure_config);
    }
    if (!e.empty()) {
      result.error = e;
      return result;
    }
  } else if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    setenv("CYCLONEDDS_URI", DFCOV_SIM_CYCLONEDDS_URI, 1);
  }
  World world(scenario, options, result);
  result.error = world.run(progress);
  return result;
}

}  // namespace dfcov::sim
