// The in-process runner's shortcut for samples (runner/sent_values.hpp): a receiver given the
// sender's own evaluated values ends with the same estimate, bit for bit, as one that evaluates
// every sample itself; the values on offer are those of the pose the last sample ends, over
// the ADF's whole window on the map (so the estimate takes them); and values that belong to
// another pose (a sample delivered a step late) are refused, not added.
#include <cstdint>
#include <cstring>

#include "dfcov/common/grid.hpp"
#include "dfcov/controller/agent_controller.hpp"
#include "runner/sent_values.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::CellWindow;
using dfcov::GridSpec;
using dfcov::Pose;
using dfcov::Status;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AgentConfig;
using dfcov::ctrl::AgentController;
using dfcov::ctrl::DynamicsKind;
using dfcov::ctrl::EvaluatedAdf;
using dfcov::ctrl::Mission;
using dfcov::ctrl::SampleOutcome;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TickInput;
using dfcov::ctrl::TickReport;
using dfcov::sim::SentValues;
using dfcov::test::Rng;

// Large: static storage.
AgentController g_sender;
AgentController g_shortcut;  // given the sender's values
AgentController g_plain;     // evaluates every sample

GridSpec grid() { return GridSpec{0.0, 0.0, 1.0, 60, 50}; }

AgentConfig config(std::uint16_t id, AdfKind kind) {
  AgentConfig c;
  c.id = id;
  c.adf.kind = kind;
  c.adf.amplitude = 3.0;
  c.adf.sigma_x_m = c.adf.sigma_y_m = 3.0;
  c.adf.fov_slope_per_m = 2.0;
  c.dynamics = kind == AdfKind::field_of_view ? DynamicsKind::unicycle : DynamicsKind::single_integrator;
  c.limits = dfcov::ctrl::Limits{2.0, 2.0};
  c.radii = dfcov::ctrl::CollisionRadii{0.5, 1.0};
  c.period_s = 0.05;
  return c;
}

void set_up(AgentController& a, const AgentConfig& c) {
  Mission m;
  m.task.kind = TaskKind::effective;
  m.task.required_coverage = 1.0;
  assert_status(a.configure(c, grid()), Status::ok);
  assert_status(a.set_mission(m), Status::ok);
}

void tick(AgentController& a, double t, const Pose& pose) {
  TickInput in;
  in.time_s = t;
  in.pose = pose;
  TickReport report;
  assert_status(a.tick(in, report), Status::ok);
}

bool same_bits(const AgentController& x, const AgentController& y) {
  for (std::size_t i = 0; i < grid().cell_count(); ++i) {
    const double a = x.estimate().value(i);
    const double b = y.estimate().value(i);
    if (std::memcmp(&a, &b, sizeof a) != 0) return false;
  }
  return true;
}

void the_shortcut_gives_the_same_bits(void** /*state*/) {
  for (const AdfKind kind : {AdfKind::field_of_view, AdfKind::gaussian}) {
    set_up(g_sender, config(1, kind));
    set_up(g_shortcut, config(2, AdfKind::gaussian));
    set_up(g_plain, config(2, AdfKind::gaussian));
    SentValues sent;
    Rng rng(kind == AdfKind::gaussian ? 11u : 12u);
    Pose p{20.0, 25.0, 0.4};
    int offered = 0;
    for (int k = 0; k < 60; ++k) {
      const double t = 0.05 * k;
      // Some steps near the map's edge: a clipped window is not on offer.
      p = Pose{p.x_m + rng.uniform(-0.3, 0.4), p.y_m + rng.uniform(-0.3, 0.3), p.theta_rad + rng.uniform(-0.2, 0.2)};
      if (k == 40) p.x_m = 2.0;
      const dfcov::ctrl::CoverageSample before = g_sender.own_sample();
      tick(g_sender, t, p);
      sent.sent(g_sender);
      tick(g_shortcut, t, Pose{55.0, 45.0, 0.0});
      tick(g_plain, t, Pose{55.0, 45.0, 0.0});
      const EvaluatedAdf* held = sent.before_last();
      if (held != nullptr && k > 0) {
        // The pose the new sample ends, over its whole window on the map.
        assert_true(held->adf.pose.x_m == before.adf.pose.x_m && held->adf.pose.y_m == before.adf.pose.y_m &&
                    held->adf.pose.theta_rad == before.adf.pose.theta_rad);
        const CellWindow whole = grid().window_of(dfcov::ctrl::adf_window(held->adf.params, held->adf.pose));
        if (held->cells.same_cells(whole)) ++offered;
      }
      const SampleOutcome a = g_shortcut.receive_sample(g_sender.own_sample(), held);
      const SampleOutcome b = g_plain.receive_sample(g_sender.own_sample());
      assert_true(a == b);
    }
    assert_true(offered > 45);
    assert_true(same_bits(g_shortcut, g_plain));
    assert_true(g_plain.estimate().value(grid().index(20, 25)) > 0.0);  // it did see the sender
  }
}

// A sample delivered one step late: the values on offer are then the next pose's, and must be
// refused. The estimates stay equal bit for bit.
void values_of_another_pose_are_refused(void** /*state*/) {
  set_up(g_sender, config(1, AdfKind::field_of_view));
  set_up(g_shortcut, config(2, AdfKind::gaussian));
  set_up(g_plain, config(2, AdfKind::gaussian));
  SentValues sent;
  dfcov::ctrl::CoverageSample late{};
  for (int k = 0; k < 30; ++k) {
    const double t = 0.05 * k;
    tick(g_sender, t, Pose{15.0 + 0.1 * k, 20.0 + 0.05 * k, 0.02 * k});
    sent.sent(g_sender);
    tick(g_shortcut, t, Pose{55.0, 45.0, 0.0});
    tick(g_plain, t, Pose{55.0, 45.0, 0.0});
    // Deliver last step's sample now, with this step's offer (which ends this step's sample).
    if (k > 0) {
      assert_true(g_shortcut.receive_sample(late, sent.before_last()) == g_plain.receive_sample(late));
    }
    late = g_sender.own_sample();
  }
  assert_true(same_bits(g_shortcut, g_plain));
  assert_true(g_plain.estimate().value(grid().index(16, 21)) > 0.0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_shortcut_gives_the_same_bits),
      cmocka_unit_test(values_of_another_pose_are_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
