// What a hostile or broken participant can hand an agent over DDS: arbitrary AgentDescriptor,
// AgentPose, Mission, CoverageSample, CoverageTile, WaypointClaim, ProximityScan and
// ConnectivityState samples (every bit pattern of the IDL structs, all fixed-size), at
// arbitrary times, through the same gates dfagent applies (docs/agent.md: the neighbour table,
// the mission decoder, the scan and connectivity verdicts) and on into the controller's tick.
// Beyond "no crash, no undefined behaviour": the table never holds more than its capacity, and
// whatever was admitted, every command the controller returns is finite and within the
// agent's limits.
#include <cmath>
#include <cstdint>

#include "dfcov/agent/connectivity_conversions.hpp"
#include "dfcov/agent/conversions.hpp"
#include "dfcov/agent/mission_decoder.hpp"
#include "dfcov/agent/neighbour_table.hpp"
#include "dfcov/agent/scan_conversions.hpp"
#include "dfcov/controller/agent_controller.hpp"
#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

using namespace dfcov;

constexpr std::uint16_t kOwnId = 1;
constexpr double kPeriod_s = 0.05;
constexpr double kMaxSpeed_mps = 1.0;
constexpr double kMaxTurn_radps = 1.0;

ctrl::AgentConfig own_config() {
  ctrl::AgentConfig c;
  c.id = kOwnId;
  c.adf.kind = ctrl::AdfKind::gaussian;
  c.adf.amplitude = 3.0;
  c.adf.sigma_x_m = c.adf.sigma_y_m = 2.0;
  c.dynamics = ctrl::DynamicsKind::single_integrator;
  c.limits = ctrl::Limits{kMaxSpeed_mps, kMaxTurn_radps};
  c.radii = ctrl::CollisionRadii{0.5, 1.0};
  c.period_s = kPeriod_s;
  return c;
}

ctrl::Mission uniform_mission() {
  ctrl::Mission m;
  m.task.kind = ctrl::TaskKind::uniform;
  m.task.uniform_level = 1.0;
  return m;
}

// The controller is large (its maps are fixed arrays): one, configured again for every input.
ctrl::AgentController& controller() {
  static ctrl::AgentController instance;
  return instance;
}

void check_command(const ctrl::Command& c) {
  fuzz::check(c.velocity_mps.allFinite() && std::isfinite(c.forward_mps) && std::isfinite(c.turn_radps), "the command is finite");
  fuzz::check(c.velocity_mps.norm() <= kMaxSpeed_mps * (1.0 + 1e-9), "the velocity is within max_speed_mps");
  fuzz::check(std::fabs(c.forward_mps) <= kMaxSpeed_mps * (1.0 + 1e-9), "the forward speed is within max_speed_mps");
  fuzz::check(std::fabs(c.turn_radps) <= kMaxTurn_radps * (1.0 + 1e-9), "the turn rate is within max_turn_radps");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  const ctrl::AgentConfig config = own_config();
  const GridSpec grid{0.0, 0.0, 1.0, 24, 24};
  ctrl::AgentController& agent = controller();
  fuzz::check(agent.configure(config, grid) == Status::ok, "the test agent configures");
  fuzz::check(agent.set_mission(uniform_mission()) == Status::ok, "the test mission is accepted");

  agent::NeighbourTable table;
  agent::TableParams params;
  params.own_id = kOwnId;
  params.period_s = kPeriod_s;
  params.range_m = (in.take<std::uint8_t>() & 1u) != 0 ? 8.0 : 0.0;
  fuzz::check(table.configure(params) == Status::ok, "the neighbour table configures");
  agent::ScanWindow scan_window;
  scan_window.own_id = kOwnId;
  scan_window.max_age_s = kPeriod_s;
  scan_window.max_ahead_s = kPeriod_s;

  double now_s = 1.0;
  Pose own{12.0, 12.0, 0.0};
  for (int step = 0; step < 256 && !in.empty(); ++step) {
    const std::uint8_t op = in.take<std::uint8_t>();
    switch (op % 9) {
      case 0:
        (void)table.add_descriptor(agent::from_msg(in.take<dfcov_msg_AgentDescriptor>()), now_s);
        break;
      case 1:
        (void)table.add_pose(agent::from_msg(in.take<dfcov_msg_AgentPose>()), now_s);
        break;
      case 2: {
        const dfcov_msg_CoverageSample m = in.take<dfcov_msg_CoverageSample>();
        if (agent::all_finite(m) && table.admit_sample(m.source_id, m.time_s, now_s) == agent::Verdict::accepted) {
          (void)agent.receive_sample(agent::from_msg(m));
        }
        break;
      }
      case 3: {
        const dfcov_msg_CoverageTile m = in.take<dfcov_msg_CoverageTile>();
        if (agent::all_finite(m) && table.admit_sample(m.source_id, m.time_s, now_s) == agent::Verdict::accepted) {
          ctrl::CoverageTile tile;
          agent::from_msg(m, tile);
          (void)agent.receive_tile(tile);
        }
        break;
      }
      case 4: {
        const dfcov_msg_WaypointClaim m = in.take<dfcov_msg_WaypointClaim>();
        if (agent::all_finite(m) && table.admit_claim(m.source_id, m.time_s, now_s) == agent::Verdict::accepted) {
          (void)agent.receive_claim(agent::from_msg(m));
        }
        break;
      }
      case 5: {  // a mission: decoded as dfagent does; only a valid one may reach the controller
        agent::DecodedMission decoded;
        if (agent::decode_mission(in.take<dfcov_msg_Mission>(), decoded) == Status::ok && !decoded.raster &&
            decoded.grid.cell_count() <= 64 * 64) {
          ctrl::AgentConfig with_gains = config;
          with_gains.gains = decoded.gains;
          if (agent.configure(with_gains, decoded.grid) != Status::ok ||
              agent.set_mission(decoded.mission) != Status::ok) {
            fuzz::check(agent.configure(config, grid) == Status::ok, "the test agent configures");
            fuzz::check(agent.set_mission(uniform_mission()) == Status::ok, "the test mission is accepted");
          }
        }
        break;
      }
      case 6: {
        scan_window.now_s = now_s;
        const dfcov_msg_ProximityScan m = in.take<dfcov_msg_ProximityScan>();
        if (agent::scan_verdict(m, scan_window) == agent::Verdict::accepted) scan_window.last_scan_s = m.time_s;
        break;
      }
      case 7:
        (void)agent::connectivity_verdict(in.take<dfcov_msg_ConnectivityState>(), kOwnId);
        break;
      default: {  // the tick, with what the table gives the controller
        now_s += kPeriod_s * static_cast<double>(1 + in.take<std::uint8_t>() % 40);
        const Span<const ctrl::NeighbourState> neighbours = table.neighbours(now_s);
        fuzz::check(neighbours.size() <= agent::kNeighbourCapacity, "the controller gets at most the capacity");
        ctrl::TickInput input;
        input.time_s = now_s;
        input.pose = own;
        input.neighbours = neighbours;
        ctrl::TickReport report;
        if (agent.tick(input, report) == Status::ok) {
          check_command(report.command);
          own.x_m += report.command.velocity_mps.x() * kPeriod_s;
          own.y_m += report.command.velocity_mps.y() * kPeriod_s;
        }
        break;
      }
    }
    fuzz::check(table.known() <= agent::kNeighbourCapacity, "the table holds at most its capacity");
  }
  return 0;
}
