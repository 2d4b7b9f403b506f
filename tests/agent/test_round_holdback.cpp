// RoundHoldback (firmware/agent/round_holdback.hpp): a neighbour's consensus state stamped at
// or after the round being run waits for a later round, so a round combines the previous
// round's states however the messages interleave.
//  - due: strictly before the round (1 µs slack for t_k + r·T/R computed twice);
//  - a held state comes out in the first round stamped after it, once, and not before;
//  - per source only the newest is held; beyond capacity the stalest is dropped and reported.
#include "dfcov/agent/round_holdback.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::agent::RoundHoldback;
namespace ctrl = dfcov::ctrl;

constexpr double kRound_s = 0.0125;  // T/R = 50 ms / 4

ctrl::ConnectivityMessage state_of(std::uint16_t id, double time_s, double x = 0.0) {
  ctrl::ConnectivityMessage m;
  m.source_id = id;
  m.time_s = time_s;
  m.state.x = x;
  return m;
}

void due_means_an_earlier_round(void** /*state*/) {
  const double t = 1.0 + 2.0 * kRound_s;
  assert_true(RoundHoldback::due(t - kRound_s, t));
  assert_false(RoundHoldback::due(t, t));                // the same round
  assert_false(RoundHoldback::due(t - 1e-9, t));         // the same round, rounded differently
  assert_false(RoundHoldback::due(t + kRound_s, t));     // a later one
  assert_true(RoundHoldback::due(t - 2e-6, t));
}

void a_held_state_comes_out_once_in_a_later_round(void** /*state*/) {
  RoundHoldback h;
  const double t = 3.0;
  assert_false(h.hold(state_of(2, t, 0.5)));
  assert_int_equal(h.size(), 1);
  ctrl::ConnectivityMessage out{};
  assert_false(h.release(t, out));  // its own round: not yet
  assert_true(h.release(t + kRound_s, out));
  assert_int_equal(out.source_id, 2);
  assert_true(out.time_s == t);
  assert_true(out.state.x == 0.5);
  assert_false(h.release(t + kRound_s, out));  // once
  assert_int_equal(h.size(), 0);
}

void newest_per_source_and_bounded(void** /*state*/) {
  RoundHoldback h;
  const double t = 5.0;
  assert_false(h.hold(state_of(7, t, 1.0)));
  assert_false(h.hold(state_of(7, t + kRound_s, 2.0)));
  assert_false(h.hold(state_of(7, t, 3.0)));  // older than the one held: ignored
  assert_int_equal(h.size(), 1);
  ctrl::ConnectivityMessage out{};
  assert_true(h.release(t + 2.0 * kRound_s, out));
  assert_true(out.state.x == 2.0);

  // More early senders than fit: the stalest gives way, and the caller is told.
  for (std::size_t i = 0; i < ctrl::kMaxNeighbours; ++i) {
    assert_false(h.hold(state_of(static_cast<std::uint16_t>(10 + i), t + static_cast<double>(i) * 1e-3)));
  }
  assert_true(h.hold(state_of(500, t + 1.0)));
  assert_int_equal(h.size(), ctrl::kMaxNeighbours);
  bool stalest_left = false;
  bool newest_there = false;
  while (h.release(t + 2.0, out)) {
    stalest_left = stalest_left || out.source_id == 10;
    newest_there = newest_there || out.source_id == 500;
  }
  assert_false(stalest_left);
  assert_true(newest_there);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(due_means_an_earlier_round),
      cmocka_unit_test(a_held_state_comes_out_once_in_a_later_round),
      cmocka_unit_test(newest_per_source_and_bounded),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
