#pragma once
// The process mode (docs/processes.md): every robot a `dfagent` process, the simulator the
// world — emulated drives on one vcan bus per robot, the plant from the drives' wheel
// velocities, motion capture, the lockstep clock, ground truth and the same RunLog as the
// in-process mode.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "runner/in_process_runner.hpp"
#include "runner/run_log.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::sim {

struct ProcessRunOptions {
  std::string out_dir;           // agent files and logs go to out_dir/agents
  std::string agent_executable;  // empty: the dfagent next to this program
  std::string can_prefix;        // interface i is "<prefix><i>", i in scenario order
  // No drives and no CAN: each agent's StepDone carries its command and the world integrates
  // it (the in-process mode's ideal plant). Lockstep only; needs no vcan, so it runs natively.
  bool ideal_actuation = false;
  std::int64_t domain_id = -1;   // < 0: 1 + pid mod 99, so parallel runs stay apart
  bool realtime = false;         // wall-clock pace, agents on their own timers
  // Agent i (scenario order) runs in network namespace "<prefix><i>": robots on separate hosts
  // (docs/processes.md, "Robots on separate hosts"). "" = every agent in ours. Ideal actuation only.
  std::string netns_prefix;
  double step_timeout_s = 2.0;   // wall-clock limit for a StepDone
  double join_timeout_s = 30.0;  // wall-clock limit for every agent's StepDone{0}
  // DDS Security (docs/security.md): a folder made by scripts/make-test-pki.sh; empty: plain.
  // The simulator and each dfagent then read `secure_config` (default: the build's
  // config/cyclonedds-secure.xml) with their own identity.
  std::string secure_pki_dir;
  std::string secure_config;
};

// What became of each agent's process and drives, in scenario order.
struct AgentOutcome {
  std::uint16_t id = 0;
  bool killed = false;           // by a fault agent_stops
  bool dead = false;             // missed a StepDone, exited or was killed
  double dead_at_s = -1.0;
  long peak_rss_kb = 0;          // VmHWM just before the process was stopped
  std::int64_t steps_done = 0;
  std::vector<std::uint32_t> axis_errors;  // per drive node (1, 2, ...), ODrive bits
  std::vector<std::uint32_t> axis_states;
  std::uint64_t watchdog_trips = 0;
  // The control mode each drive was last set to (ODrive's Control_Mode: 1 torque, 2 velocity,
  // 0 never set); whether the plant ran the robot's body from the drives' torques, and the
  // largest wheel torque it took from them (docs/processes.md, "Robots with mass").
  std::vector<std::uint32_t> axis_control_modes;
  std::vector<double> axis_torque_control_s;  // simulated time in closed-loop torque control
  bool torque_mode = false;
  double peak_wheel_torque_nm = 0.0;
  int exit_status = -1;          // waitpid status
  // Connectivity (docs/processes.md): its ConnectivityStates the world heard, the consensus
  // rounds whose state did not arrive within the round's wait, and its last λ̂2 (NaN: none).
  std::uint64_t connectivity_states = 0;
  std::uint64_t consensus_rounds_missed = 0;
  double lambda2_estimate = std::numeric_limits<double>::quiet_NaN();
  // Obstacles: the ProximityScans the world sent it, and those its controller took in (its
  // last AgentStatus).
  std::uint64_t scans_sent = 0;
  std::uint64_t scans_used = 0;
  // Its health as its last AgentStatus told it: loop overruns, its longest tick and rejected
  // samples since start, and the fault bits of that tick (firmware/agent fault_bits.hpp).
  std::uint64_t loop_overruns = 0;
  std::uint64_t worst_cycle_us = 0;
  std::uint64_t rejected_samples = 0;
  std::uint32_t faults = 0;
};

struct ProcessResult {
  RunLog log;
  std::vector<AgentOutcome> agents;
  std::uint32_t domain_id = 0;
  bool ideal_actuation = false;  // ProcessRunOptions::ideal_actuation
  bool secure = false;           // ran with DDS Security
  // What the simulator's link dropped because a sample's id was not the one its writer's
  // partition binds (firmware/dds partitions.hpp), and writers found speaking for a held id.
  std::uint64_t world_wrong_partition = 0;
  std::uint64_t world_id_conflicts = 0;
  // --realtime: how far the world fell behind the wall clock at worst (0 when it kept the pace;
  // NaN in lockstep). A world that falls behind applies each robot's latest command for longer
  // than the robot meant, so such a run does not describe real robots (docs/processes.md).
  double realtime_lag_max_s = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t run_id = 0;  // SimClock.run_id of this run, in every agent file
  std::string error;  // empty on success
};

ProcessResult run_processes(const Scenario& scenario, const ProcessRunOptions& options,
                            const ProgressFn& progress = {});

// The dfagent next to this executable (/proc/self/exe's folder).
std::string default_agent_executable();

// Why the scenario cannot run in process mode, or empty (checked before anything starts).
std::string process_mode_refusal(const Scenario& scenario);

// Adds the process-mode facts (per-agent drive errors, peak RSS, deaths) to summary.json
// under "processes". Empty on success.
std::string add_process_summary(const std::string& summary_path, const ProcessResult& result);

// Names of the ODrive axis error bits the emulated drives raise ("WATCHDOG_TIMER_EXPIRED", ...).
std::vector<std::string> axis_error_names(std::uint32_t bits);

}  // namespace dfcov::sim
