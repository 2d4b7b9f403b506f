// The stall test of the switching policy reads the motion the guards let through
// (docs/framework.md §7): an agent whose step the descent check cuts below the stall threshold
// (32 fast neighbours around it) leaves coverage mode for a waypoint, although its raw gradient
// is far above the threshold; an agent that is not held back (half as many neighbours, and slow,
// so their possible moves cost it little), with a gradient as large, stays in coverage mode.
#include <cmath>

#include "dfcov/controller/agent_controller.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AgentConfig;
using dfcov::ctrl::AgentController;
using dfcov::ctrl::Mission;
using dfcov::ctrl::Mode;
using dfcov::ctrl::NeighbourState;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TickInput;
using dfcov::ctrl::TickReport;

AgentController g_agent;  // large: static storage
constexpr int kRing = 32;
NeighbourState g_ring[kRing];

AgentConfig gaussian_agent() {
  AgentConfig c;
  c.id = 1;
  c.adf.amplitude = 3.0;
  c.adf.sigma_x_m = c.adf.sigma_y_m = 3.0;
  c.limits = dfcov::ctrl::Limits{2.0, 2.0};
  c.period_s = 0.05;
  return c;
}

// `count` field-of-view neighbours evenly on rings 3–5 m around (30, 30), all beyond R, looking
// inwards: fast, their possible moves make the descent check charge the agent heavily.
void place_ring(int count, double speed_mps) {
  for (int k = 0; k < count; ++k) {
    const double angle = 2.0 * kPi * k / count;
    const double radius = 3.0 + (k % 3);
    NeighbourState& n = g_ring[k];
    n.id = static_cast<std::uint16_t>(10 + k);
    n.adf.params.kind = AdfKind::field_of_view;
    n.adf.params.amplitude = 3.0;
    n.adf.params.sigma_x_m = 3.0;
    n.adf.params.fov_slope_per_m = 2.0;
    n.adf.params.fov_angle_rad = kPi / 2.0;
    n.adf.pose = Pose{30.0 + radius * std::cos(angle), 30.0 + radius * std::sin(angle), angle + kPi + 0.3};
    n.limits = dfcov::ctrl::Limits{speed_mps, speed_mps};
  }
}

TickReport tick_at(double time_s, const Pose& pose, int neighbours) {
  TickInput in;
  in.time_s = time_s;
  in.pose = pose;
  in.neighbours = Span<const NeighbourState>(g_ring, static_cast<std::size_t>(neighbours));
  TickReport report;
  assert_int_equal(g_agent.tick(in, report), Status::ok);
  return report;
}

void setup_effective() {
  assert_int_equal(g_agent.configure(gaussian_agent(), GridSpec{0.0, 0.0, 1.0, 60, 60}), Status::ok);
  Mission m;
  m.task.kind = TaskKind::effective;
  m.task.required_coverage = 1.0;
  assert_int_equal(g_agent.set_mission(m), Status::ok);
}

void held_back_agent_switches_to_a_waypoint(void** /*state*/) {
  place_ring(kRing, 4.0);
  setup_effective();
  const Pose pose{31.0, 30.0, 0.0};
  const TickReport first = tick_at(1.0, pose, kRing);
  const double stall = gaussian_agent().switching.stall_gradient;
  assert_true(first.mode == Mode::coverage);
  assert_true(first.xi_gradient.norm() > 5.0 * stall);  // raw gradient far above the threshold
  assert_true(first.descent_scale > 0.0);
  assert_true(first.descent_scale * first.xi_gradient.norm() < stall);  // the allowed motion is not
  assert_true(first.neighbours_in_range == 0);                           // and nobody is within R
  const TickReport second = tick_at(1.05, pose, kRing);
  assert_true(second.mode == Mode::waypoint);
}

void free_agent_with_the_same_gradient_keeps_covering(void** /*state*/) {
  place_ring(kRing / 2, 0.01);
  setup_effective();
  const Pose pose{31.0, 30.0, 0.0};
  const TickReport first = tick_at(1.0, pose, kRing / 2);
  assert_true(first.descent_scale == 1.0);
  assert_true(first.xi_gradient.norm() > 5.0 * gaussian_agent().switching.stall_gradient);
  const TickReport second = tick_at(1.05, pose, kRing / 2);
  assert_true(second.mode == Mode::coverage);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(held_back_agent_switches_to_a_waypoint),
      cmocka_unit_test(free_agent_with_the_same_gradient_keeps_covering),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
