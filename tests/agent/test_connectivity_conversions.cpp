// ConnectivityState (idl/dfcov.idl) ↔ ctrl::ConnectivityMessage, and the checks a received
// state passes before the λ2 estimator sees it (firmware/agent/connectivity_conversions.hpp):
//  - both directions carry every field bit for bit (values with no short binary form, so a
//    swapped or narrowed member shows);
//  - a NaN or infinity in any of the eight numbers is not_finite, whichever it is;
//  - a state claiming our own id is own_id, one from id 0 (no estimator has it) bad_params;
//  - the estimator's answers map to verdicts (capacity → table_full).
#include <cmath>
#include <cstring>
#include <limits>

#include "dfcov/agent/connectivity_conversions.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::agent::connectivity_verdict;
using dfcov::agent::Verdict;
namespace ctrl = dfcov::ctrl;

constexpr std::uint16_t kOwnId = 3;

ctrl::ConnectivityMessage sample_message() {
  ctrl::ConnectivityMessage c;
  c.source_id = 517;
  c.time_s = 12.337500000000001;
  c.x_m = -4.1;
  c.y_m = 29.9;
  c.state.x = -1.7320508075688772;
  c.state.z_mean = 1.0e-7;
  c.state.w_mean = -0.3;
  c.state.z_square = 0.9321;
  c.state.w_square = 2.5e3;
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void assert_same(const ctrl::ConnectivityMessage& a, const ctrl::ConnectivityMessage& b) {
  assert_int_equal(a.source_id, b.source_id);
  assert_true(same_bits(a.time_s, b.time_s));
  assert_true(same_bits(a.x_m, b.x_m));
  assert_true(same_bits(a.y_m, b.y_m));
  assert_true(same_bits(a.state.x, b.state.x));
  assert_true(same_bits(a.state.z_mean, b.state.z_mean));
  assert_true(same_bits(a.state.w_mean, b.state.w_mean));
  assert_true(same_bits(a.state.z_square, b.state.z_square));
  assert_true(same_bits(a.state.w_square, b.state.w_square));
}

void every_field_travels_both_ways(void** /*state*/) {
  const ctrl::ConnectivityMessage c = sample_message();
  const dfcov_msg_ConnectivityState m = dfcov::agent::to_msg(c);
  // The wire struct field by field, not only the round trip: a swap in both directions would
  // pass a round trip.
  assert_int_equal(m.source_id, 517);
  assert_true(same_bits(m.time_s, c.time_s));
  assert_true(same_bits(m.x_m, c.x_m));
  assert_true(same_bits(m.y_m, c.y_m));
  assert_true(same_bits(m.state.x, c.state.x));
  assert_true(same_bits(m.state.z_mean, c.state.z_mean));
  assert_true(same_bits(m.state.w_mean, c.state.w_mean));
  assert_true(same_bits(m.state.z_square, c.state.z_square));
  assert_true(same_bits(m.state.w_square, c.state.w_square));
  assert_same(dfcov::agent::from_msg(m), c);
  assert_true(dfcov::agent::all_finite(m));
  assert_int_equal(static_cast<int>(connectivity_verdict(m, kOwnId)), static_cast<int>(Verdict::accepted));
}

void a_non_finite_number_anywhere_is_refused(void** /*state*/) {
  const dfcov_msg_ConnectivityState good = dfcov::agent::to_msg(sample_message());
  double dfcov_msg_ConnectivityState::*const top[] = {&dfcov_msg_ConnectivityState::time_s,
                                                      &dfcov_msg_ConnectivityState::x_m,
                                                      &dfcov_msg_ConnectivityState::y_m};
  double dfcov_msg_ConsensusState::*const inner[] = {&dfcov_msg_ConsensusState::x, &dfcov_msg_ConsensusState::z_mean,
                                                     &dfcov_msg_ConsensusState::w_mean,
                                                     &dfcov_msg_ConsensusState::z_square,
                                                     &dfcov_msg_ConsensusState::w_square};
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  int refused = 0;
  for (const double b : bad) {
    for (auto member : top) {
      dfcov_msg_ConnectivityState m = good;
      m.*member = b;
      assert_false(dfcov::agent::all_finite(m));
      assert_int_equal(static_cast<int>(connectivity_verdict(m, kOwnId)), static_cast<int>(Verdict::not_finite));
      ++refused;
    }
    for (auto member : inner) {
      dfcov_msg_ConnectivityState m = good;
      m.state.*member = b;
      assert_false(dfcov::agent::all_finite(m));
      assert_int_equal(static_cast<int>(connectivity_verdict(m, kOwnId)), static_cast<int>(Verdict::not_finite));
      ++refused;
    }
  }
  assert_int_equal(refused, 24);  // 8 numbers × 3 kinds of non-finite
}

void own_id_and_id_zero_are_refused(void** /*state*/) {
  dfcov_msg_ConnectivityState m = dfcov::agent::to_msg(sample_message());
  m.source_id = kOwnId;
  assert_int_equal(static_cast<int>(connectivity_verdict(m, kOwnId)), static_cast<int>(Verdict::own_id));
  m.source_id = 0;
  assert_int_equal(static_cast<int>(connectivity_verdict(m, kOwnId)), static_cast<int>(Verdict::bad_params));
  // Not finite is reported first: the message is garbage whatever its id says.
  m.state.x = std::nan("");
  assert_int_equal(static_cast<int>(connectivity_verdict(m, kOwnId)), static_cast<int>(Verdict::not_finite));
}

void estimator_answers_map_to_verdicts(void** /*state*/) {
  assert_int_equal(static_cast<int>(connectivity_verdict(Status::ok)), static_cast<int>(Verdict::accepted));
  assert_int_equal(static_cast<int>(connectivity_verdict(Status::not_finite)), static_cast<int>(Verdict::not_finite));
  assert_int_equal(static_cast<int>(connectivity_verdict(Status::capacity_exceeded)),
                   static_cast<int>(Verdict::table_full));
  assert_int_equal(static_cast<int>(connectivity_verdict(Status::invalid_argument)),
                   static_cast<int>(Verdict::bad_params));
  assert_int_equal(static_cast<int>(connectivity_verdict(Status::not_configured)),
                   static_cast<int>(Verdict::bad_params));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_field_travels_both_ways),
      cmocka_unit_test(a_non_finite_number_anywhere_is_refused),
      cmocka_unit_test(own_id_and_id_zero_are_refused),
      cmocka_unit_test(estimator_answers_map_to_verdicts),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
