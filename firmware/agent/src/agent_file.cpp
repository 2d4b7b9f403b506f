#include "dfcov/agent/agent_file.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "agent_file_connectivity.hpp"
#include "agent_file_drift.hpp"
#include "agent_file_obstacles.hpp"
#include "agent_file_reader.hpp"

namespace dfcov::agent {

namespace {

using detail::Bound;
using detail::Reader;
using detail::bounds_of;
using detail::text_of;

// The drives' send rates, checked against what the drive layer builds on them
// (drive::validate).
void read_send_periods(Reader& r, const toml::table* can, CanSettings& out) {
  r.number(can, "can", "heartbeat_period_s", Bound::positive, out.heartbeat_period_s);
  r.number(can, "can", "encoder_period_s", Bound::positive, out.encoder_period_s);
  const double longest_s = drive::longest_send_period_s(drive::AxisConfig{}.conflict_window_s);
  const std::pair<const char*, double> periods[] = {{"heartbeat_period_s", out.heartbeat_period_s},
                                                     {"encoder_period_s", out.encoder_period_s}};
  for (const auto& [key, period_s] : periods) {
    const toml::node* at = r.node_of(can, key);
    if (at != nullptr && period_s > longest_s) {
      r.error_at(at->source(), std::string("'can.") + key + "' must be at most " + std::to_string(longest_s) +
                                   " s (the node-conflict window must hold two periods)");
    }
  }
  if (out.heartbeat_timeout_s < drive::shortest_heartbeat_timeout_s(out.heartbeat_period_s)) {
    const toml::node* at = r.node_of(can, "heartbeat_timeout_s");
    if (at == nullptr) at = r.node_of(can, "heartbeat_period_s");
    if (at != nullptr) {
      r.error_at(at->source(), "'can.heartbeat_timeout_s' must be at least twice 'can.heartbeat_period_s' "
                               "(one late heartbeat would make a healthy drive silent)");
    }
  }
}

void read_can(Reader& r, const toml::table* can, CanSettings& out) {
  if (can == nullptr) return;
  r.check_keys(*can, "can", {"interface", "base", "nodes", "wheel_radius_m", "track_width_m", "half_wheelbase_m",
                             "half_track_m", "max_wheel_revps", "heartbeat_timeout_s", "heartbeat_period_s",
                             "encoder_period_s", "watchdog",
                             "drive_watchdog_timeout_s", "watchdog_timeout_endpoint", "enable_watchdog_endpoint",
                             "recovery_max_attempts", "control_mode", "max_wheel_torque_nm"});
  if (const toml::node* n = r.node_of(can, "interface")) {
    const auto* s = n->as_string();
    if (s == nullptr) {
      r.error_at(n->source(), "'can.interface' must be a string (\"\" = ideal actuation)");
    } else if (s->get().size() >= 16) {
      r.error_at(n->source(), "'can.interface' is longer than a network interface name (15 characters)");
    } else {
      out.interface_name.fill('\0');
      s->get().copy(out.interface_name.data(), s->get().size());
    }
  }
  const int base = r.choice(can, "can", "base", {"differential", "mecanum"});
  if (base >= 0) out.base = static_cast<BaseKindSetting>(base);
  if (const toml::node* n = r.node_of(can, "nodes")) {
    const auto* array = n->as_array();
    if (array == nullptr || array->size() > 4 || array->empty()) {
      r.error_at(n->source(), "'can.nodes' must be an array of 2 (differential) or 4 (mecanum) node ids");
    } else {
      out.nodes.clear();
      for (const toml::node& item : *array) {
        const auto* i = item.as_integer();
        if (i == nullptr || i->get() < 0 || i->get() > 63) {
          r.error_at(item.source(), "'can.nodes' entries must be integers in 0..63");
          continue;
        }
        (void)out.nodes.push_back(static_cast<std::uint8_t>(i->get()));
      }
      const std::size_t wheels = out.base == BaseKindSetting::mecanum ? 4u : 2u;
      if (out.nodes.size() == array->size() && array->size() != wheels) {
        r.error_at(n->source(), "'can.nodes' needs " + std::to_string(wheels) + " node ids for this base");
      }
    }
  }
  r.number(can, "can", "wheel_radius_m", Bound::positive, out.wheel_radius_m);
  r.number(can, "can", "track_width_m", Bound::positive, out.track_width_m);
  r.number(can, "can", "half_wheelbase_m", Bound::positive, out.half_wheelbase_m);
  r.number(can, "can", "half_track_m", Bound::positive, out.half_track_m);
  r.number(can, "can", "max_wheel_revps", Bound::positive, out.max_wheel_revps);
  r.number(can, "can", "heartbeat_timeout_s", Bound::positive, out.heartbeat_timeout_s);
  read_send_periods(r, can, out);
  // The order of the choices is that of drive::WatchdogPolicy.
  const int watchdog = r.choice(can, "can", "watchdog", {"verify", "trust"});
  if (watchdog >= 0) out.watchdog = static_cast<drive::WatchdogPolicy>(watchdog);
  r.number(can, "can", "drive_watchdog_timeout_s", Bound::positive, out.drive_watchdog_timeout_s);
  std::int64_t value = 0;
  if (r.integer(can, "can", "watchdog_timeout_endpoint", 0, 65535, value)) {
    out.watchdog_timeout_endpoint = static_cast<std::uint16_t>(value);
  }
  if (r.integer(can, "can", "enable_watchdog_endpoint", 0, 65535, value)) {
    out.enable_watchdog_endpoint = static_cast<std::uint16_t>(value);
  }
  if (r.integer(can, "can", "recovery_max_attempts", 0, drive::kMaxRecoveryAttempts, value)) {
    out.recovery_max_attempts = static_cast<std::uint32_t>(value);
  }
  // The order of the choices is that of drive::ControlMode. Absent: what robot.dynamics needs
  // (parse_agent_text fills it in once the dynamics is known).
  const int mode = r.choice(can, "can", "control_mode", {"velocity", "torque"});
  if (mode >= 0) out.control_mode = static_cast<drive::ControlMode>(mode);
  r.number(can, "can", "max_wheel_torque_nm", Bound::positive, out.max_wheel_torque_nm);
}

// [loop] time_base, clock_check, max_clock_error_s, run_id (docs/time-base.md).
void read_time_base(Reader& r, const toml::table* loop, AgentSettings& s) {
  // The orders of the choices are those of TimeBase and ClockCheck.
  const int base = r.choice(loop, "loop", "time_base", {"simulator", "wall"});
  if (base >= 0) s.time.base = static_cast<TimeBase>(base);
  const int check = r.choice(loop, "loop", "clock_check", {"require", "off"});
  if (check >= 0) s.time.check = static_cast<ClockCheck>(check);
  r.number(loop, "loop", "max_clock_error_s", Bound::non_negative, s.time.max_clock_error_s);
  if (s.time.max_clock_error_s > kMaxClockError_s) {
    r.error_at(r.node_of(loop, "max_clock_error_s")->source(),
               "'loop.max_clock_error_s' above " + std::to_string(kMaxClockError_s) +
                   " s is not a synchronised clock (the guard would age every pose by twice it)");
  }
  std::int64_t run_id = 0;
  if (r.integer(loop, "loop", "run_id", 0, std::numeric_limits<std::int64_t>::max(), run_id)) {
    s.time.run_id = static_cast<std::uint64_t>(run_id);
  }
}

void read_robot(Reader& r, const toml::table* robot, AgentSettings& out) {
  if (robot == nullptr) return;
  std::vector<std::string> keys{"dynamics",       "steering",           "look_ahead_m",   "max_speed_mps",
                                "max_turn_radps", "collision_radius_m", "comms_radius_m", "guard_share",
                                "start_x_m",      "start_y_m",          "start_theta_rad"};
  for (std::string& k : detail::drift_robot_keys()) keys.push_back(std::move(k));
  r.check_keys(*robot, "robot", keys);
  ctrl::AgentConfig& c = out.robot;
  const int dynamics = r.choice(robot, "robot", "dynamics",
                                std::vector<std::string>(std::begin(kDynamicsNames), std::end(kDynamicsNames)));
  if (dynamics >= 0) c.dynamics = static_cast<ctrl::DynamicsKind>(dynamics);
  const int steering = r.choice(robot, "robot", "steering", {"automatic", "direct", "look_ahead"});
  if (steering >= 0) c.steering = static_cast<ctrl::Steering>(steering);
  r.number(robot, "robot", "look_ahead_m", Bound::positive, c.look_ahead_m);
  r.number(robot, "robot", "max_speed_mps", Bound::positive, c.limits.max_speed_mps);
  r.number(robot, "robot", "max_turn_radps", Bound::positive, c.limits.max_turn_radps);
  r.number(robot, "robot", "collision_radius_m", Bound::positive, c.radii.safety_m);
  r.number(robot, "robot", "comms_radius_m", Bound::positive, c.radii.detection_m);
  r.number(robot, "robot", "guard_share", Bound::positive, c.guard_share);
  r.number(robot, "robot", "start_x_m", Bound::any, out.start.x_m);
  r.number(robot, "robot", "start_y_m", Bound::any, out.start.y_m);
  r.number(robot, "robot", "start_theta_rad", Bound::any, out.start.theta_rad);
  detail::read_drift(r, robot, c);
}

void read_adf(Reader& r, const toml::table* adf, ctrl::AdfParams& a) {
  if (adf == nullptr) return;
  std::vector<std::string> keys = {"kind"};
  for (const ctrl::AdfRealField& f : ctrl::kAdfRealFields) keys.emplace_back(f.key);
  r.check_keys(*adf, "adf", keys);
  const int kind = r.choice(adf, "adf", "kind", {"gaussian", "field_of_view", "polynomial"});
  if (kind >= 0) a.kind = static_cast<ctrl::AdfKind>(kind);
  // Every row is checked, read by this kind or not: a file that sets one wrong is wrong either way.
  for (const ctrl::AdfRealField& f : ctrl::kAdfRealFields) {
    double v = 0.0;
    const toml::node* node = r.finite_number(adf, "adf", f.key, v);
    if (node == nullptr) continue;
    if (!ctrl::within(f, v)) {
      r.error_at(node->source(), "'" + Reader::qualified("adf", f.key) + "' must be " +
                                     bounds_of(f, std::numeric_limits<double>::infinity()) + " (" + f.doc +
                                     "), got " + text_of(v));
      continue;
    }
    a.*f.member = v;
  }
}

void read_switching(Reader& r, const toml::table* sw, ctrl::SwitchingParams& p) {
  if (sw == nullptr) return;
  r.check_keys(*sw, "switching", {"stall_gradient", "recover_gradient", "reach_m", "uncovered_share",
                                  "claim_exclusion_m", "claim_timeout_s", "idle_recheck_s"});
  r.number(sw, "switching", "stall_gradient", Bound::non_negative, p.stall_gradient);
  r.number(sw, "switching", "recover_gradient", Bound::non_negative, p.recover_gradient);
  r.number(sw, "switching", "reach_m", Bound::positive, p.reach_m);
  r.number(sw, "switching", "uncovered_share", Bound::non_negative, p.uncovered_share);
  r.number(sw, "switching", "claim_exclusion_m", Bound::non_negative, p.claim_exclusion_m);
  r.number(sw, "switching", "claim_timeout_s", Bound::positive, p.claim_timeout_s);
  r.number(sw, "switching", "idle_recheck_s", Bound::positive, p.idle_recheck_s);
}

void read_comms(Reader& r, const toml::table* comms, CommsSettings& c) {
  if (comms == nullptr) return;
  r.check_keys(*comms, "comms", {"range_m", "neighbour_timeout_s", "tiles_per_tick", "wait_for_neighbours"});
  r.number(comms, "comms", "range_m", Bound::non_negative, c.range_m);
  r.number(comms, "comms", "neighbour_timeout_s", Bound::positive, c.neighbour_timeout_s);
  std::int64_t tiles = 0;
  if (r.integer(comms, "comms", "tiles_per_tick", 0, kMaxTilesPerTick, tiles)) c.tiles_per_tick = static_cast<std::int32_t>(tiles);
  std::int64_t wait = 0;
  if (r.integer(comms, "comms", "wait_for_neighbours", 0, kMaxWaitForNeighbours, wait)) {
    c.wait_for_neighbours = static_cast<std::uint16_t>(wait);
  }
}

std::string explain(Status s) {
  return std::string("the settings are rejected (") + status_name(s) +
         "): check robot.max_speed_mps against period_s, guard_share and the radii "
         "(comms_radius_m > collision_radius_m), switching.recover_gradient > stall_gradient, "
         "and that can.base matches robot.dynamics (differential: unicycle or dynamic_unicycle, mecanum: "
         "single_integrator or double_integrator), and the second-order limits and body";
}

// The rules that tie keys together, each reported at the key that breaks it.
void check_across_keys(Reader& r, const toml::table& root, const AgentSettings& s) {
  const auto at = [&](const char* table, const char* key) -> const toml::node* {
    const toml::node* t = root.get(table);
    const toml::node* n = t != nullptr && t->is_table() ? t->as_table()->get(key) : nullptr;
    return n != nullptr ? n : t;
  };
  const auto report = [&](const toml::node* where, const std::string& message) {
    if (where != nullptr) {
      r.error_at(where->source(), message);
    } else {
      r.error_in_file(message);
    }
  };
  const ctrl::AgentConfig& c = s.robot;
  const auto dynamics_name = [](ctrl::DynamicsKind d) { return kDynamicsNames[static_cast<std::size_t>(d)]; };
  if (!s.can.ideal()) {
    const bool differential = s.can.base == BaseKindSetting::differential;
    if (s.can.base != base_kind_for(c.dynamics)) {
      report(at("can", "base"), std::string("'can.base' = \"") + (differential ? "differential" : "mecanum") +
                                    "\" needs robot.dynamics = " +
                                    (differential ? "\"unicycle\" or \"dynamic_unicycle\""
                                                  : "\"single_integrator\" or \"double_integrator\"") +
                                    ", not \"" + dynamics_name(c.dynamics) +
                                    "\" (a unicycle, with mass or not, is a differential base; a single or double "
                                    "integrator a mecanum one)");
    }
    const bool torque = s.can.control_mode == drive::ControlMode::torque;
    if (s.can.control_mode != control_mode_for(c.dynamics)) {
      report(at("can", "control_mode"),
             std::string("'can.control_mode' = \"") + (torque ? "torque" : "velocity") + "\" cannot drive robot.dynamics = \"" +
                 dynamics_name(c.dynamics) + "\" (a robot with drift commands wheel torques, a first-order one wheel "
                                             "velocities; leave the key out to get the right one)");
    } else if (torque && !(s.can.max_wheel_torque_nm > 0.0)) {
      report(at("can", "max_wheel_torque_nm"),
             std::string("'can.max_wheel_torque_nm' is required in torque mode (robot.dynamics = \"") +
                 dynamics_name(c.dynamics) + "\"): the largest torque a wheel's drive may be sent, N·m");
    }
  }
  if (s.time.base == TimeBase::wall && s.clock != ClockKind::monotonic) {
    report(at("loop", "time_base"), "'loop.time_base' = \"wall\" needs loop.clock = \"monotonic\" (a lockstep agent "
                                    "ticks on the simulator's steps, which are its time)");
  }
  if (c.radii.detection_m <= c.radii.safety_m) {
    report(at("robot", "comms_radius_m"), "'robot.comms_radius_m' must be greater than collision_radius_m");
    return;
  }
  if (c.switching.recover_gradient <= c.switching.stall_gradient) {
    report(at("switching", "recover_gradient"), "'switching.recover_gradient' must be greater than stall_gradient");
    return;
  }
  if (c.guard_share < 1.0 && c.limits.max_speed_mps > ctrl::max_safe_speed_mps(c)) {
    report(at("robot", "max_speed_mps"), "'robot.max_speed_mps' is above what the safety guard allows with this "
                                         "period, guard_share, radii and [obstacles] (" +
                                             std::to_string(ctrl::max_safe_speed_mps(c)) + " m/s)");
  }
}

}  // namespace

std::string parse_agent_text(const std::string& text, const std::string& source_name,
                             const SettingsOverrides& overrides, AgentSettings& out) {
  Reader r(source_name);
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    r.error_at(e.source(), std::string(e.description()));
    return r.joined();
  }
  AgentSettings s;
  r.check_keys(root, "", {"agent_id", "loop", "dds", "can", "robot", "adf", "switching", "comms", "connectivity",
                          "obstacles"});
  std::int64_t id = 0;
  const bool has_id = r.integer(&root, "", "agent_id", 0, 65535, id);
  if (!has_id && root.get("agent_id") == nullptr && !overrides.agent_id) r.error_in_file("'agent_id' is required");

  const toml::table* loop = r.sub(root, "loop");
  if (loop != nullptr) r.check_keys(*loop, "loop",
                                  {"clock", "period_s", "lock_memory", "priority", "cpu", "overrun_hold_after_ticks",
                                   "overrun_release_after_ticks", "time_base", "clock_check", "max_clock_error_s",
                                   "run_id"});
  const int clock = r.choice(loop, "loop", "clock", {"lockstep", "monotonic"});
  if (clock >= 0) s.clock = static_cast<ClockKind>(clock);
  r.number(loop, "loop", "period_s", Bound::positive, s.period_s);
  read_time_base(r, loop, s);
  const int lock = r.choice(loop, "loop", "lock_memory", {"off", "try", "require"});
  if (lock >= 0) s.realtime.memory_lock = static_cast<runtime::MemoryLock>(lock);
  std::int64_t priority = s.realtime.priority;
  if (r.integer(loop, "loop", "priority", 0, runtime::kMaxFifoPriority, priority)) {
    s.realtime.priority = static_cast<std::int32_t>(priority);
  }
  std::int64_t cpu = s.realtime.cpu;
  if (r.integer(loop, "loop", "cpu", -1, 1023, cpu)) s.realtime.cpu = static_cast<std::int32_t>(cpu);
  std::int64_t ticks = 0;
  if (r.integer(loop, "loop", "overrun_hold_after_ticks", 0, kMaxOverrunTicks, ticks)) {
    s.overrun.hold_after_ticks = static_cast<std::int32_t>(ticks);
  }
  if (r.integer(loop, "loop", "overrun_release_after_ticks", 1, kMaxOverrunTicks, ticks)) {
    s.overrun.release_after_ticks = static_cast<std::int32_t>(ticks);
  }

  const toml::table* dds = r.sub(root, "dds");
  if (dds != nullptr) r.check_keys(*dds, "dds", {"domain_id"});
  std::int64_t domain = 0;
  if (r.integer(dds, "dds", "domain_id", 0, 232, domain)) s.domain_id = static_cast<std::uint32_t>(domain);

  const toml::table* can = r.sub(root, "can");
  read_can(r, can, s.can);
  read_robot(r, r.sub(root, "robot"), s);
  if (r.node_of(can, "control_mode") == nullptr) s.can.control_mode = control_mode_for(s.robot.dynamics);
  read_adf(r, r.sub(root, "adf"), s.robot.adf);
  read_switching(r, r.sub(root, "switching"), s.robot.switching);
  read_comms(r, r.sub(root, "comms"), s.comms);
  const toml::table* connectivity = r.sub(root, "connectivity");
  detail::read_connectivity(r, connectivity, s.robot.connectivity);
  const toml::table* obstacles = r.sub(root, "obstacles");
  detail::read_obstacles(r, obstacles, s.robot.obstacles);

  if (overrides.agent_id) {
    if (*overrides.agent_id < 0 || *overrides.agent_id > 65535) {
      r.error_in_file("--agent-id must be in 0..65535");
    } else {
      id = *overrides.agent_id;
    }
  }
  if (overrides.domain_id) {
    if (*overrides.domain_id < 0 || *overrides.domain_id > 232) {
      r.error_in_file("--domain-id must be in 0..232");
    } else {
      s.domain_id = static_cast<std::uint32_t>(*overrides.domain_id);
    }
  }
  if (overrides.can_interface) {
    if (overrides.can_interface->size() >= 16) {
      r.error_in_file("--can-interface is longer than a network interface name");
    } else {
      s.can.interface_name.fill('\0');
      overrides.can_interface->copy(s.can.interface_name.data(), overrides.can_interface->size());
    }
  }
  if (r.failed()) return r.joined();
  s.agent_id = static_cast<std::uint16_t>(id);
  s.robot.id = s.agent_id;
  s.robot.period_s = s.period_s;
  // The obstacle radii first: the speed rule of check_across_keys needs them sound.
  detail::check_obstacles(r, obstacles, s.robot.obstacles);
  if (!r.failed()) check_across_keys(r, root, s);
  if (!r.failed()) detail::check_connectivity(r, connectivity, s.agent_id, s.robot.connectivity);
  if (r.failed()) return r.joined();
  const Status status = validate(s);
  if (!is_ok(status)) {
    r.error_in_file(explain(status));
    return r.joined();
  }
  out = s;
  return {};
}

std::string load_agent_file(const std::string& path, const SettingsOverrides& overrides, AgentSettings& out) {
  std::ifstream in(path);
  if (!in) return path + ": cannot be read\n";
  std::stringstream text;
  text << in.rdbuf();
  return parse_agent_text(text.str(), path, overrides, out);
}

}  // namespace dfcov::agent
