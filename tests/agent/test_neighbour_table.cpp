// NeighbourTable (firmware/agent/neighbour_table.hpp): who is known, which poses and messages are
// used, expiry (covering → false, then forgotten), the R_com filter, and the rejection reasons.
#include <cmath>
#include <limits>

#include "dfcov/agent/input_verdict.hpp"
#include "dfcov/agent/neighbour_table.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Pose;
using dfcov::agent::check_stamp;
using dfcov::agent::kNeighbourCapacity;
using dfcov::agent::NeighbourDescriptor;
using dfcov::agent::NeighbourPose;
using dfcov::agent::NeighbourTable;
using dfcov::agent::TableParams;
using dfcov::agent::Verdict;
using dfcov::agent::VerdictCounters;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TableParams params(double range_m = 0.0) {
  TableParams p;
  p.own_id = 1;
  p.period_s = 0.05;
  p.timeout_s = 1.0;
  p.forget_after_s = 10.0;
  p.range_m = range_m;
  return p;
}

NeighbourDescriptor descriptor(std::uint16_t id) {
  NeighbourDescriptor d;
  d.id = id;
  d.max_speed_mps = 1.0;
  d.max_turn_radps = 1.0;
  d.collision_radius_m = 0.5;
  d.comms_radius_m = 2.0;
  return d;
}

NeighbourPose pose(std::uint16_t id, double t_s, double x_m, double y_m = 0.0) {
  NeighbourPose p;
  p.id = id;
  p.time_s = t_s;
  p.pose = Pose{x_m, y_m, 0.0};
  return p;
}

#define ASSERT_VERDICT(expected, actual) assert_string_equal(verdict_name(expected), verdict_name(actual))

void a_pose_needs_a_descriptor_first(void** /*state*/) {
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(params())), 0);
  ASSERT_VERDICT(Verdict::unknown_id, t.add_pose(pose(2, 1.0, 3.0), 1.0));
  // Not a neighbour yet, but a body to avoid (a_body_without_a_descriptor_is_still_avoided).
  assert_int_equal(t.neighbours(1.0).size(), 1);
  assert_false(t.neighbours(1.0)[0].covering);
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));
  assert_int_equal(t.neighbours(1.0).size(), 0);  // known, but nowhere yet
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, 1.0, 3.0), 1.0));
  const auto n = t.neighbours(1.0);
  assert_int_equal(n.size(), 1);
  assert_int_equal(n[0].id, 2);
  assert_true(n[0].covering);
  assert_close(n[0].adf.pose.x_m, 3.0, 0.0, 0.0);
  assert_close(n[0].adf.params.sigma_x_m, 1.0, 0.0, 0.0);
}

void own_id_and_non_finite_are_rejected(void** /*state*/) {
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(params())), 0);
  ASSERT_VERDICT(Verdict::own_id, t.add_descriptor(descriptor(1), 0.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));
  ASSERT_VERDICT(Verdict::own_id, t.add_pose(pose(1, 1.0, 0.0), 1.0));
  ASSERT_VERDICT(Verdict::not_finite, t.add_pose(pose(2, 1.0, kNan), 1.0));
  ASSERT_VERDICT(Verdict::not_finite, t.add_pose(pose(2, kNan, 0.0), 1.0));
  NeighbourPose p = pose(2, 1.0, 0.0);
  p.pose.theta_rad = std::numeric_limits<double>::infinity();
  ASSERT_VERDICT(Verdict::not_finite, t.add_pose(p, 1.0));
  assert_int_equal(t.neighbours(1.0).size(), 0);  // nothing bad got in
  NeighbourDescriptor d = descriptor(3);
  d.adf.sigma_x_m = kNan;
  ASSERT_VERDICT(Verdict::not_finite, t.add_descriptor(d, 0.0));
  d.adf.sigma_x_m = -1.0;
  ASSERT_VERDICT(Verdict::bad_params, t.add_descriptor(d, 0.0));
  d = descriptor(3);
  d.dynamics = static_cast<dfcov::ctrl::DynamicsKind>(7);
  ASSERT_VERDICT(Verdict::bad_params, t.add_descriptor(d, 0.0));
  assert_null(t.descriptor(3));
  // A robot with mass is a neighbour like any other.
  d = descriptor(4);
  d.dynamics = dfcov::ctrl::DynamicsKind::dynamic_unicycle;
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(d, 0.0));
  d = descriptor(5);
  d.dynamics = dfcov::ctrl::DynamicsKind::double_integrator;
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(d, 0.0));
}

void time_only_moves_forward_and_stays_plausible(void** /*state*/) {
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(params())), 0);
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, 5.0, 1.0), 5.0));
  ASSERT_VERDICT(Verdict::stale, t.add_pose(pose(2, 5.0, 2.0), 5.0));   // duplicate
  ASSERT_VERDICT(Verdict::stale, t.add_pose(pose(2, 4.95, 2.0), 5.0));  // out of order
  ASSERT_VERDICT(Verdict::future, t.add_pose(pose(2, 5.2, 2.0), 5.1));  // > one period ahead
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, 5.15, 2.0), 5.1));  // within one period
  assert_close(t.neighbours(5.1)[0].adf.pose.x_m, 2.0, 0.0, 0.0);
  ASSERT_VERDICT(Verdict::too_old, check_stamp(params(), 3.99, 5.0));
  ASSERT_VERDICT(Verdict::accepted, check_stamp(params(), 4.0, 5.0));
}

// Wall time base: two clocks may disagree by clock_disagreement_s, so every pose is that much
// older to the guards, and a stamp that much ahead is not yet from the future.
void clock_disagreement_ages_poses_and_widens_the_future(void** /*state*/) {
  TableParams p = params();
  p.clock_disagreement_s = 0.02;
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(p)), 0);
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, 5.0, 1.0), 5.0));
  assert_close(t.neighbours(5.3)[0].age_s, 0.32, 1e-12, 0.0);
  assert_close(t.neighbours(4.9)[0].age_s, 0.02, 1e-12, 0.0);  // ahead of us: only the disagreement
  ASSERT_VERDICT(Verdict::accepted, check_stamp(p, 5.069, 5.0));
  ASSERT_VERDICT(Verdict::future, check_stamp(p, 5.071, 5.0));
  ASSERT_VERDICT(Verdict::future, check_stamp(params(), 5.051, 5.0));
  // Strangers too.
  ASSERT_VERDICT(Verdict::unknown_id, t.add_pose(pose(3, 5.0, 4.0), 5.0));
  for (const auto& n : t.neighbours(5.1)) assert_close(n.age_s, 0.12, 1e-12, 0.0);
  p.clock_disagreement_s = -0.01;
  assert_int_not_equal(static_cast<int>(t.configure(p)), 0);
}

void a_silent_neighbour_stops_covering_then_is_forgotten(void** /*state*/) {
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(params())), 0);
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, 1.0, 4.0), 1.0));
  assert_true(t.neighbours(2.0)[0].covering);         // 1 s: still within the timeout
  auto n = t.neighbours(2.01);
  assert_int_equal(n.size(), 1);
  assert_false(n[0].covering);                        // silent: avoided, not covering
  assert_close(n[0].adf.pose.x_m, 4.0, 0.0, 0.0);  // where it was last seen
  assert_int_equal(t.neighbours(11.0).size(), 1);
  assert_int_equal(t.neighbours(11.01).size(), 0);    // forgotten after 10 s
  assert_non_null(t.descriptor(2));                   // but still known: it may speak again
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, 12.0, 5.0), 12.0));
  assert_true(t.neighbours(12.0)[0].covering);
}

void the_comms_range_filters_neighbours_and_their_messages(void** /*state*/) {
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(params(5.0))), 0);
  t.set_own_pose(Pose{0.0, 0.0, 0.0});
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(3), 0.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, 1.0, 3.0, 4.0), 1.0));   // 5 m: in range
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(3, 1.0, 3.0, 4.01), 1.0));  // just beyond
  const auto n = t.neighbours(1.0);
  assert_int_equal(n.size(), 1);
  assert_int_equal(n[0].id, 2);
  ASSERT_VERDICT(Verdict::accepted, t.admit_sample(2, 1.0, 1.0));
  ASSERT_VERDICT(Verdict::out_of_range, t.admit_sample(3, 1.0, 1.0));
  ASSERT_VERDICT(Verdict::out_of_range, t.admit(3, 1.0, 1.0));
  ASSERT_VERDICT(Verdict::out_of_range, t.admit_claim(3, 1.0, 1.0));
  t.set_own_pose(Pose{1.0, 1.0, 0.0});  // we moved: 3 comes into range
  assert_int_equal(t.neighbours(1.0).size(), 2);
  ASSERT_VERDICT(Verdict::accepted, t.admit(3, 1.0, 1.0));
}

void sample_and_claim_streams_have_their_own_order(void** /*state*/) {
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(params())), 0);
  ASSERT_VERDICT(Verdict::unknown_id, t.admit_sample(2, 1.0, 1.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));
  ASSERT_VERDICT(Verdict::own_id, t.admit_sample(1, 1.0, 1.0));
  ASSERT_VERDICT(Verdict::accepted, t.admit_sample(2, 1.0, 1.0));
  ASSERT_VERDICT(Verdict::stale, t.admit_sample(2, 1.0, 1.0));
  ASSERT_VERDICT(Verdict::accepted, t.admit_claim(2, 1.0, 1.0));  // not affected by the samples
  ASSERT_VERDICT(Verdict::stale, t.admit_claim(2, 0.9, 1.0));
  ASSERT_VERDICT(Verdict::not_finite, t.admit(2, kNan, 1.0));
  ASSERT_VERDICT(Verdict::future, t.admit(2, 1.1, 1.0));
  ASSERT_VERDICT(Verdict::too_old, t.admit(2, -0.5, 1.0));
  ASSERT_VERDICT(Verdict::accepted, t.admit(2, 0.5, 1.0));  // tiles: no per-id order
  ASSERT_VERDICT(Verdict::accepted, t.admit(2, 0.5, 1.0));
}

void the_table_has_a_fixed_capacity(void** /*state*/) {
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(params())), 0);
  for (std::size_t i = 0; i < kNeighbourCapacity; ++i) {
    const auto id = static_cast<std::uint16_t>(10 + i);
    ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(id), 0.0));
    ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(id, 1.0, static_cast<double>(i)), 1.0));
  }
  ASSERT_VERDICT(Verdict::table_full, t.add_descriptor(descriptor(500), 0.0));
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(10), 0.0));  // an update still fits
  assert_int_equal(t.neighbours(1.0).size(), kNeighbourCapacity);
  TableParams bad = params();
  bad.forget_after_s = 0.5;  // shorter than the timeout
  assert_int_not_equal(static_cast<int>(t.configure(bad)), 0);
}

// A flood of descriptors from agents that never speak fills the table; once they have been
// silent for forget_after_s, real newcomers take their slots, the silent longest first, and
// an agent that keeps sending poses is never pushed out.
void silent_agents_give_their_slots_to_newcomers(void** /*state*/) {
  NeighbourTable t;
  const TableParams p = params();
  assert_int_equal(static_cast<int>(t.configure(p)), 0);
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(2), 0.0));  // real, speaks all along
  for (std::size_t i = 1; i < kNeighbourCapacity; ++i) {
    ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(static_cast<std::uint16_t>(100 + i)), 0.1 * i));
  }
  const double forget_s = p.forget_after_s;
  // Just before the first fake has been silent for forget_after_s: still full.
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, forget_s + 0.05, 0.0), forget_s + 0.05));
  ASSERT_VERDICT(Verdict::table_full, t.add_descriptor(descriptor(7), forget_s + 0.05));
  assert_int_equal(t.evictions(), 0);
  // After it: the newcomer takes the slot of the fake that came first (101), then the next.
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(2, forget_s + 0.15, 0.0), forget_s + 0.15));
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(7), forget_s + 0.15));
  assert_null(t.descriptor(101));
  assert_non_null(t.descriptor(102));
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(8), forget_s + 0.25));
  assert_null(t.descriptor(102));
  assert_int_equal(t.evictions(), 2);
  // The speaking agent and the newcomers stay; the table is still at capacity.
  assert_non_null(t.descriptor(2));
  assert_non_null(t.descriptor(7));
  assert_non_null(t.descriptor(8));
  assert_int_equal(t.known(), kNeighbourCapacity);
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(7, forget_s + 0.3, 1.0), forget_s + 0.3));
}

void counters_sum_rejections_but_not_range_drops(void** /*state*/) {
  VerdictCounters c;
  c.count(Verdict::accepted);
  c.count(Verdict::not_finite);
  c.count(Verdict::unknown_id);
  c.count(Verdict::unknown_id);
  c.count(Verdict::out_of_range);
  assert_int_equal(c.rejected(), 3);
  assert_int_equal(c.of(Verdict::unknown_id), 2);
  assert_int_equal(c.of(Verdict::out_of_range), 1);
}

// A pose that arrives before its sender's descriptor (a lossy radio delays the descriptor by
// seconds) is no coverage input, but the body is avoided: non-covering, with the table's
// assumed limits, for timeout_s after its last pose; at most kStrangerCapacity of them, the one
// heard least recently giving way; time only moves forward per id.
void a_body_without_a_descriptor_is_still_avoided(void** /*state*/) {
  TableParams p = params();
  p.stranger_limits.max_speed_mps = 4.0;
  p.stranger_limits.max_turn_radps = 3.0;
  NeighbourTable t;
  assert_int_equal(static_cast<int>(t.configure(p)), 0);
  ASSERT_VERDICT(Verdict::unknown_id, t.add_pose(pose(7, 1.00, 2.0, 1.0), 1.0));
  auto n = t.neighbours(1.05);
  assert_int_equal(n.size(), 1);
  assert_int_equal(n[0].id, 7);
  assert_false(n[0].covering);
  assert_close(n[0].adf.pose.x_m, 2.0, 0.0, 0.0);
  assert_close(n[0].adf.pose.y_m, 1.0, 0.0, 0.0);
  assert_close(n[0].age_s, 0.05, 1e-12, 0.0);
  assert_close(n[0].limits.max_speed_mps, 4.0, 0.0, 0.0);
  assert_close(n[0].limits.max_turn_radps, 3.0, 0.0, 0.0);
  // An older or repeated stamp does not move it; a newer one does.
  (void)t.add_pose(pose(7, 0.90, 9.0), 1.0);
  (void)t.add_pose(pose(7, 1.00, 9.0), 1.0);
  assert_close(t.neighbours(1.05)[0].adf.pose.x_m, 2.0, 0.0, 0.0);
  (void)t.add_pose(pose(7, 1.05, 2.5), 1.05);
  assert_close(t.neighbours(1.05)[0].adf.pose.x_m, 2.5, 0.0, 0.0);
  // Implausible stamps are not believed for safety either.
  (void)t.add_pose(pose(8, 5.0, 1.0), 1.05);
  (void)t.add_pose(pose(8, kNan, 1.0), 1.05);
  assert_int_equal(t.strangers(), 1);
  // Silent for longer than the timeout: no longer avoided.
  assert_int_equal(t.neighbours(1.05 + p.timeout_s).size(), 1);
  assert_int_equal(t.neighbours(1.06 + p.timeout_s).size(), 0);
  // A full set of strangers: the one heard least recently gives way.
  for (std::uint16_t id = 10; id < 10 + dfcov::agent::kStrangerCapacity; ++id) {
    (void)t.add_pose(pose(id, 2.0 + 0.01 * id, 1.0), 2.2);
  }
  assert_int_equal(t.strangers(), dfcov::agent::kStrangerCapacity);
  (void)t.add_pose(pose(30, 2.2, 1.0), 2.2);
  assert_int_equal(t.strangers(), dfcov::agent::kStrangerCapacity);
  bool has_30 = false;
  bool has_7 = false;
  for (const auto& s : t.neighbours(2.2)) {
    has_30 = has_30 || s.id == 30;
    has_7 = has_7 || s.id == 7;
  }
  assert_true(has_30);
  assert_false(has_7);  // 7 (heard at 1.05) gave way
  // Its descriptor makes it a neighbour like any other: the stranger entry goes.
  ASSERT_VERDICT(Verdict::accepted, t.add_descriptor(descriptor(30), 2.2));
  assert_int_equal(t.strangers(), dfcov::agent::kStrangerCapacity - 1);
  ASSERT_VERDICT(Verdict::accepted, t.add_pose(pose(30, 2.25, 1.0), 2.25));
  int as_neighbour = 0;
  for (const auto& s : t.neighbours(2.25)) as_neighbour += s.id == 30 && s.covering ? 1 : 0;
  assert_int_equal(as_neighbour, 1);
  // Limits that bound nothing are refused at configure.
  p.stranger_limits.max_speed_mps = 0.0;
  assert_int_not_equal(static_cast<int>(t.configure(p)), 0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_pose_needs_a_descriptor_first),
      cmocka_unit_test(own_id_and_non_finite_are_rejected),
      cmocka_unit_test(time_only_moves_forward_and_stays_plausible),
      cmocka_unit_test(clock_disagreement_ages_poses_and_widens_the_future),
      cmocka_unit_test(a_silent_neighbour_stops_covering_then_is_forgotten),
      cmocka_unit_test(the_comms_range_filters_neighbours_and_their_messages),
      cmocka_unit_test(sample_and_claim_streams_have_their_own_order),
      cmocka_unit_test(the_table_has_a_fixed_capacity),
      cmocka_unit_test(silent_agents_give_their_slots_to_newcomers),
      cmocka_unit_test(counters_sum_rejections_but_not_range_drops),
      cmocka_unit_test(a_body_without_a_descriptor_is_still_avoided),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
