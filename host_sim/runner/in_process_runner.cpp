#include "runner/in_process_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <unordered_map>

#include "runner/connectivity_rounds.hpp"
#include "runner/estimate_gap.hpp"
#include "runner/message_bus.hpp"
#include "runner/sent_values.hpp"
#include "runner/step_recorder.hpp"
#include "world/drift_plant.hpp"
#include "world/obstacle_world.hpp"
#include "world/plant.hpp"
#include "world/proximity_sensor.hpp"

namespace dfcov::sim {

namespace {

struct SimAgent {
  std::unique_ptr<ctrl::AgentController> controller;  // large: on the heap, made at start
  Pose pose{};
  // The true velocity: a second-order robot's plant state; for a first-order one, what its
  // last command made it do (nothing reads it but the log).
  ctrl::Velocity velocity{};
  double energy = 0.0;  // E_i: Σ uᵀRu · T over the commands sent
  bool dead = false;
  const char* mode = "coverage";
  SentValues sent;  // what its coverage pass evaluated for its last two samples
};

// Holds the command for one period. First-order robots are the ideal plant (the controller's
// own model); second-order ones the true base with its own mass and friction.
void act(SimAgent& agent, const AgentSpec& spec, const ctrl::Command& command, double period_s) {
  if (!ctrl::is_second_order(spec.config.dynamics)) {
    agent.pose = integrate_pose(agent.pose, command, period_s);
    const bool unicycle = spec.config.dynamics == ctrl::DynamicsKind::unicycle;
    const Vec2 heading(std::cos(agent.pose.theta_rad), std::sin(agent.pose.theta_rad));
    agent.velocity = {unicycle ? Vec2(command.forward_mps * heading) : command.velocity_mps, command.turn_radps};
    return;
  }
  const PlantState next =
      integrate_drift({agent.pose, agent.velocity.linear_mps, agent.velocity.turn_radps}, command, spec.plant, period_s);
  agent.pose = next.pose;
  agent.velocity = {next.velocity_mps, next.turn_radps};
}

std::string configure_agents(const Scenario& scenario, std::vector<SimAgent>& agents) {
  for (const AgentSpec& spec : scenario.agents) {
    SimAgent agent;
    agent.controller = std::make_unique<ctrl::AgentController>();
    agent.pose = spec.start;
    agent.velocity = spec.start_velocity;
    Status s = agent.controller->configure(spec.config, scenario.grid);
    if (is_ok(s)) s = agent.controller->set_mission(scenario.mission);
    if (is_ok(s) && !scenario.density_raster.empty()) {
      s = agent.controller->set_density_raster(
          Span<const float>(scenario.density_raster.data(), scenario.density_raster.size()));
    }
    if (!is_ok(s)) {
      return "agent " + std::to_string(spec.config.id) + ": " + status_name(s);
    }
    agents.push_back(std::move(agent));
  }
  return {};
}

// Every agent's Î at a map snapshot. Only at the logged map times: a copy per agent of a map is
// too much to keep at every step of a long run.
void keep_estimates(const std::vector<SimAgent>& agents, MapSnapshot& snapshot) {
  snapshot.estimates.clear();
  for (const SimAgent& a : agents) {
    const ctrl::CoverageEstimate& estimate = a.controller->estimate();
    std::vector<double> values(estimate.grid().cell_count());
    for (std::size_t cell = 0; cell < values.size(); ++cell) values[cell] = estimate.value(cell);
    snapshot.estimates.push_back(std::move(values));
  }
}

}  // namespace

InProcessResult run_in_process(const Scenario& scenario, const ProgressFn& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  InProcessResult result;
  RunLog& log = result.log;
  log.mode = "in-process";

  std::vector<SimAgent> agents;
  result.error = configure_agents(scenario, agents);
  if (!result.error.empty()) return result;
  for (const AgentSpec& spec : scenario.agents) log.agent_ids.push_back(spec.config.id);
  log.controller_errors.assign(agents.size(), 0);

  StepRecorder recorder(scenario, log);
  std::vector<TrueAgentState> states(agents.size());
  std::unordered_map<std::uint16_t, std::size_t> index_of_id;  // a sample names its sender by id
  for (std::size_t i = 0; i < agents.size(); ++i) index_of_id[scenario.agents[i].config.id] = i;

  const std::int64_t total_steps = step_of(scenario.duration_s, scenario.period_s);
  std::vector<ctrl::NeighbourState> neighbours;
  neighbours.reserve(agents.size());
  std::vector<ctrl::Command> commands(agents.size());
  std::size_t next_retask = 0;
  MessageBus bus(scenario.comms);
  std::vector<Vec2> positions(agents.size());
  std::vector<bool> alive(agents.size());
  // The obstacles exist only here; each agent learns of them through its own sensor.
  const ObstacleWorld obstacle_world(scenario.obstacles, scenario.grid.bounds());
  std::vector<ProximitySensor> sensors;
  for (const AgentSpec& spec : scenario.agents) sensors.emplace_back(spec.sensor, spec.config.id, obstacle_world);
  ConnectivityRounds rounds(scenario);
  std::vector<RoundAgent> round_agents;
  round_agents.reserve(agents.size());
  std::vector<double> estimated(scenario.grid.cell_count());  // one agent's Î, at a metrics step
  std::vector<double> information(scenario.grid.cell_count());  // the true I, at a metrics step

  log.setup_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (std::int64_t step = 0; step <= total_steps; ++step) {
    const double t_s = static_cast<double>(step) * scenario.period_s;
    for (const FaultSpec& fault : scenario.faults) {
      if (fault.kind != FaultKind::agent_stops || t_s < fault.at_s) continue;
      for (std::size_t i = 0; i < agents.size(); ++i) {
        if (scenario.agents[i].config.id == fault.agent_id) {
          agents[i].dead = true;
          agents[i].mode = "dead";
        }
      }
    }

    // [[retask]]: every controller gets the new mission; the truth follows the new task and
    // ξ/ξ0 is measured from its start.
    while (next_retask < scenario.retasks.size() && t_s + 1e-9 >= scenario.retasks[next_retask].at_s) {
      const RetaskSpec& retask = scenario.retasks[next_retask++];
      const ctrl::Mission mission{retask.task, scenario.mission.cost};
      for (std::size_t i = 0; i < agents.size(); ++i) {
        Status s = agents[i].controller->set_mission(mission);
        if (is_ok(s) && !retask.raster.empty()) {
          s = agents[i].controller->set_density_raster(Span<const float>(retask.raster.data(), retask.raster.size()));
        }
        if (!is_ok(s)) ++log.controller_errors[i];
      }
      recorder.retask(mission, retask.raster);
    }

    // The step's consensus rounds come before the ticks (and the log), so that the tick and
    // the logged λ̂2 at t are the freshest estimate.
    if (rounds.enabled()) {
      round_agents.clear();
      for (const SimAgent& a : agents) round_agents.push_back({a.controller.get(), a.pose, !a.dead});
      rounds.run(step, round_agents, bus, log.controller_errors);
    }

    // Tell: the truth and the logs describe the state at t, before this step's commands.
    for (std::size_t i = 0; i < agents.size(); ++i) {
      states[i] = {agents[i].pose, !agents[i].dead, agents[i].mode};
      states[i].energy = agents[i].energy;
      states[i].speed_mps = agents[i].velocity.linear_mps.norm();
      states[i].last_values = agents[i].sent.last();
      // A dead robot's estimate is frozen, not an estimate of anything.
      if (rounds.enabled() && !agents[i].dead) {
        states[i].lambda2_estimate = agents[i].controller->lambda2_estimate();
      }
    }
    recorder.record(step, t_s, states);
    if (step == total_steps) {
      // No tick follows the last logged state: its estimates are those of the step before.
      const std::size_t n = agents.size();
      if (recorder.coverage_task() && log.agents.size() >= 2 * n) {
        for (std::size_t i = 0; i < n; ++i) {
          log.agents[log.agents.size() - n + i].estimate_error = log.agents[log.agents.size() - 2 * n + i].estimate_error;
        }
      }
      if (recorder.coverage_task() && recorder.mapped()) keep_estimates(agents, log.maps.back());
      break;
    }

    // Sense and decide: every controller sees the same snapshot of the others.
    for (std::size_t i = 0; i < agents.size(); ++i) {
      commands[i] = ctrl::Command::stop(scenario.agents[i].config.dynamics);
      if (agents[i].dead) continue;
      if (obstacle_world.size() > 0 && sensors[i].scan_due(t_s)) {
        if (!is_ok(agents[i].controller->receive_scan(sensors[i].scan(agents[i].pose, t_s)))) ++log.controller_errors[i];
      }
      neighbours.clear();
      for (std::size_t j = 0; j < agents.size(); ++j) {
        if (j == i) continue;
        // Same-instant poses (age 0): the world is one snapshot for every controller.
        neighbours.push_back({scenario.agents[j].config.id, {scenario.agents[j].config.adf, agents[j].pose},
                              !agents[j].dead, 0.0, scenario.agents[j].config.limits});
      }
      ctrl::TickInput input;
      input.time_s = t_s;
      input.pose = agents[i].pose;
      input.velocity = agents[i].velocity;
      input.neighbours = Span<const ctrl::NeighbourState>(neighbours.data(), neighbours.size());
      ctrl::TickReport report;
      const Status s = agents[i].controller->tick(input, report);
      if (!is_ok(s)) ++log.controller_errors[i];
      agents[i].energy += report.input_power * scenario.period_s;
      ++log.ticks;
      if (report.guard_scale < 1.0) ++log.ticks_guarded;
      if (report.descent_scale < 1.0) ++log.ticks_descent_shortened;
      agents[i].mode = ctrl::mode_name(report.mode);
      commands[i] = report.command;
    }
    // Tell: pose samples, waypoint claims and tiles go out over the simulated radio; what is
    // due is delivered after the ticks, for the receivers' next tick (at least one period late).
    if (recorder.coverage_task()) {
      for (std::size_t i = 0; i < agents.size(); ++i) {
        positions[i] = agents[i].pose.position();
        alive[i] = !agents[i].dead;
      }
      Message m;  // one buffer for every message of the step: a Message holds a whole tile
      for (std::size_t i = 0; i < agents.size(); ++i) {
        if (agents[i].dead) continue;
        m.kind = Message::Kind::sample;
        m.sample = agents[i].controller->own_sample();
        agents[i].sent.sent(*agents[i].controller);
        bus.broadcast(m, i, t_s, positions, alive);
        m.kind = Message::Kind::claim;
        m.claim = agents[i].controller->own_claim();
        bus.broadcast(m, i, t_s, positions, alive);
        m.kind = Message::Kind::tile;
        for (std::int32_t k = 0; k < scenario.comms.tiles_per_tick; ++k) {
          if (is_ok(agents[i].controller->next_tile(m.tile))) bus.broadcast(m, i, t_s, positions, alive);
        }
      }
      bus.deliver_due(t_s, [&](std::size_t receiver, const Message& message) {
        ctrl::AgentController& to = *agents[receiver].controller;
        if (agents[receiver].dead) return;
        if (message.kind == Message::Kind::sample) {
          const auto sender = index_of_id.find(message.sample.source_id);
          const ctrl::EvaluatedAdf* held = sender == index_of_id.end() ? nullptr : agents[sender->second].sent.before_last();
          (void)to.receive_sample(message.sample, held);
        }
        if (message.kind == Message::Kind::claim) (void)to.receive_claim(message.claim);
        if (message.kind == Message::Kind::tile) (void)to.receive_tile(message.tile);
      });
    }

    // Each estimate against the truth, both at t: after the tick (which brings an estimate to
    // t) and after the deliveries (which complete what it can know of t).
    if (recorder.coverage_task() && recorder.logged()) {
      recorder.information_map(information);
      const std::size_t first_row = log.agents.size() - agents.size();
      for (std::size_t i = 0; i < agents.size(); ++i) {
        agents[i].controller->estimate().values_row(0, static_cast<std::int32_t>(estimated.size()), estimated.data());
        const EstimateGap gap = estimate_gap(estimated.data(), information.data(), information.size(),
                                             scenario.mission.task.required_coverage, log.estimate_max_excess);
        log.estimate_max_excess = gap.excess;
        log.agents[first_row + i].estimate_error = gap.task_error / scenario.mission.task.required_coverage;
      }
    }
    if (recorder.coverage_task() && recorder.mapped()) keep_estimates(agents, log.maps.back());

    // Act: a dead robot's stop command is no force either, so one with drift coasts to rest.
    for (std::size_t i = 0; i < agents.size(); ++i) act(agents[i], scenario.agents[i], commands[i], scenario.period_s);
    if (progress && step % 200 == 0) progress(t_s, scenario.duration_s);
  }

  if (obstacle_world.size() > 0) {
    log.believed_occupied.assign(scenario.grid.cell_count(), 0.0);
    for (const SimAgent& a : agents) {
      const Span<const float> weights = a.controller->weights();
      for (std::size_t cell = 0; cell < weights.size(); ++cell) log.believed_occupied[cell] += weights[cell] == 0.0f ? 1.0 : 0.0;
    }
  }
  log.messages_sent = bus.sent();
  log.messages_lost = bus.lost();
  log.messages_out_of_range = bus.out_of_range();
  log.steps = total_steps;
  log.simulated_s = static_cast<double>(total_steps) * scenario.period_s;
  log.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace dfcov::sim
