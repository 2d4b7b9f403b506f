// What obstacles add to the wire (idl/dfcov.idl) and how the agent takes it
// (firmware/agent/scan_conversions.hpp, conversions.hpp):
//  - a scan travels both ways: +inf is "no return", a finite range a return, the bearings and
//    the maximum range narrow to float and back, beams beyond the count are zeroed (+inf) on the
//    wire and unused in the controller's scan, the agent's pose becomes the sensor's pose;
//  - narrowing keeps a return at the maximum range valid (the controller checks [0, max]);
//  - every check of scan_verdict: NaN or −inf in a used number, +inf only as a range, a count
//    beyond the array, a range outside [0, max], another agent's scan, stale, future, too old,
//    and the window's edges; the controller's answers map to verdicts;
//  - a tile's occupied bits travel both ways, word for word.
#include <cmath>
#include <limits>

#include "dfcov/agent/conversions.hpp"
#include "dfcov/agent/scan_conversions.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Pose;
using dfcov::Status;
using dfcov::agent::scan_verdict;
using dfcov::agent::ScanWindow;
using dfcov::agent::Verdict;
namespace ctrl = dfcov::ctrl;

constexpr std::uint16_t kOwnId = 4;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

#define ASSERT_VERDICT(expected, actual) \
  assert_string_equal(dfcov::agent::verdict_name(expected), dfcov::agent::verdict_name(actual))

// Three beams: a return, no return, a return clamped to the maximum range (4.7 m, which float
// cannot hold exactly).
ctrl::ProximityScan sample_scan() {
  ctrl::ProximityScan s;
  s.agent_id = kOwnId;
  s.time_s = 12.5;
  s.sensor_pose = Pose{1.0, 2.0, 0.5};  // the world's: it must not travel
  s.max_range_m = 4.7;
  s.count = 3;
  s.beams[0] = {0.0, 1.25, true};
  s.beams[1] = {2.0943951023931953, 0.0, false};
  s.beams[2] = {-2.0943951023931953, 4.7, true};
  s.beams[5] = {1.0, 2.0, true};  // beyond the count: not sent
  return s;
}

dfcov_msg_ProximityScan sample_msg() {
  dfcov_msg_ProximityScan m{};
  dfcov::agent::to_msg(sample_scan(), m);
  return m;
}

ScanWindow window_at(double now_s) {
  ScanWindow w;
  w.own_id = kOwnId;
  w.now_s = now_s;
  // Binary fractions, so that the edges below are exact.
  w.max_age_s = 0.25;
  w.max_ahead_s = 0.25;
  return w;
}

void a_scan_travels_both_ways(void** /*state*/) {
  const dfcov_msg_ProximityScan m = sample_msg();
  assert_int_equal(m.agent_id, kOwnId);
  assert_true(m.time_s == 12.5);
  assert_true(m.max_range_m == 4.7f);
  assert_int_equal(m.count, 3);
  assert_true(m.ranges_m[0] == 1.25f);
  assert_true(m.ranges_m[1] == kInf);
  assert_true(m.ranges_m[2] == 4.7f);
  assert_true(m.bearings_rad[1] == static_cast<float>(2.0943951023931953));
  for (std::size_t k = 3; k < dfcov_msg_kMaxProximityRays; ++k) {
    assert_true(m.ranges_m[k] == kInf);
    assert_true(m.bearings_rad[k] == 0.0f);
  }

  ctrl::ProximityScan got;
  got.beams[7] = {0.3, 1.0, true};  // stale content of the buffer must not survive
  const Pose own{-3.0, 7.5, -1.0};
  dfcov::agent::from_msg(m, own, got);
  assert_int_equal(got.agent_id, kOwnId);
  assert_true(got.time_s == 12.5);
  assert_true(got.sensor_pose.x_m == own.x_m && got.sensor_pose.y_m == own.y_m);
  assert_true(got.sensor_pose.theta_rad == own.theta_rad);
  assert_true(got.max_range_m == static_cast<double>(4.7f));
  assert_int_equal(got.count, 3);
  assert_true(got.beams[0].returned && got.beams[0].range_m == 1.25 && got.beams[0].bearing_rad == 0.0);
  assert_false(got.beams[1].returned);
  assert_true(got.beams[1].bearing_rad == static_cast<double>(static_cast<float>(2.0943951023931953)));
  assert_true(got.beams[2].returned && got.beams[2].range_m == got.max_range_m);
  assert_false(got.beams[7].returned);
  assert_false(got.beams[5].returned);
  // The return at the maximum range is still within it after narrowing.
  assert_int_equal(static_cast<int>(ctrl::validate(got)), static_cast<int>(Status::ok));
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, window_at(12.5)));
}

void non_finite_numbers_are_refused_but_inf_is_no_return(void** /*state*/) {
  const ScanWindow w = window_at(12.5);
  dfcov_msg_ProximityScan m = sample_msg();
  m.ranges_m[0] = kInf;  // a used beam without a return is fine
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, w));

  m = sample_msg();
  m.ranges_m[0] = kNan;
  ASSERT_VERDICT(Verdict::not_finite, scan_verdict(m, w));
  m = sample_msg();
  m.ranges_m[2] = -kInf;
  ASSERT_VERDICT(Verdict::not_finite, scan_verdict(m, w));
  m = sample_msg();
  m.bearings_rad[1] = kNan;
  ASSERT_VERDICT(Verdict::not_finite, scan_verdict(m, w));
  m = sample_msg();
  m.bearings_rad[0] = kInf;
  ASSERT_VERDICT(Verdict::not_finite, scan_verdict(m, w));
  m = sample_msg();
  m.time_s = std::nan("");
  ASSERT_VERDICT(Verdict::not_finite, scan_verdict(m, w));
  m = sample_msg();
  m.max_range_m = kInf;  // an endless sensor is no sensor
  ASSERT_VERDICT(Verdict::not_finite, scan_verdict(m, w));
  // Beyond the count nothing is read.
  m = sample_msg();
  m.ranges_m[3] = kNan;
  m.bearings_rad[31] = -kInf;
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, w));
}

void malformed_scans_are_bad_params(void** /*state*/) {
  const ScanWindow w = window_at(12.5);
  dfcov_msg_ProximityScan m = sample_msg();
  m.count = dfcov_msg_kMaxProximityRays + 1;
  ASSERT_VERDICT(Verdict::bad_params, scan_verdict(m, w));
  m = sample_msg();
  m.count = dfcov_msg_kMaxProximityRays;  // the full array is fine
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, w));
  m = sample_msg();
  m.ranges_m[0] = std::nextafter(4.7f, 10.0f);  // one float past the maximum
  ASSERT_VERDICT(Verdict::bad_params, scan_verdict(m, w));
  m = sample_msg();
  m.ranges_m[0] = -1e-6f;
  ASSERT_VERDICT(Verdict::bad_params, scan_verdict(m, w));
  m = sample_msg();
  m.ranges_m[0] = 0.0f;  // touching
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, w));
  m = sample_msg();
  m.max_range_m = 0.0f;
  ASSERT_VERDICT(Verdict::bad_params, scan_verdict(m, w));
  m = sample_msg();
  m.agent_id = kOwnId + 1;
  ASSERT_VERDICT(Verdict::not_ours, scan_verdict(m, w));
}

void the_stamp_must_fit_the_tick(void** /*state*/) {
  const dfcov_msg_ProximityScan m = sample_msg();  // stamped 12.5
  ScanWindow w = window_at(12.5);
  w.last_scan_s = 12.5;
  ASSERT_VERDICT(Verdict::stale, scan_verdict(m, w));
  w.last_scan_s = std::nextafter(12.5, 0.0);
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, w));
  // now − max_age ≤ stamp ≤ now + max_ahead, with the window's edges inside.
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, window_at(12.75)));
  ASSERT_VERDICT(Verdict::too_old, scan_verdict(m, window_at(std::nextafter(12.75, 20.0))));
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(m, window_at(12.25)));
  ASSERT_VERDICT(Verdict::future, scan_verdict(m, window_at(std::nextafter(12.25, 0.0))));
}

void controller_answers_map_to_verdicts(void** /*state*/) {
  ASSERT_VERDICT(Verdict::accepted, scan_verdict(Status::ok));
  ASSERT_VERDICT(Verdict::not_finite, scan_verdict(Status::not_finite));
  ASSERT_VERDICT(Verdict::not_ours, scan_verdict(Status::unknown_id));
  ASSERT_VERDICT(Verdict::bad_params, scan_verdict(Status::invalid_argument));
  ASSERT_VERDICT(Verdict::bad_params, scan_verdict(Status::not_configured));
}

void occupied_bits_travel_both_ways(void** /*state*/) {
  ctrl::CoverageTile t;
  t.source_id = 9;
  t.coverage_per_count = 1.0 / 32768.0;
  t.occupied = {0x8000000000000001ull, 0x0123456789abcdefull, 0ull, 0xfedcba9876543210ull};
  dfcov_msg_CoverageTile m{};
  dfcov::agent::to_msg(t, m);
  assert_true(m.occupied[0] == 0x8000000000000001ull);
  assert_true(m.occupied[1] == 0x0123456789abcdefull);
  assert_true(m.occupied[2] == 0ull);
  assert_true(m.occupied[3] == 0xfedcba9876543210ull);
  ctrl::CoverageTile back;
  back.occupied.fill(~0ull);  // every word must be written, none left over
  dfcov::agent::from_msg(m, back);
  for (std::size_t w = 0; w < back.occupied.size(); ++w) assert_true(back.occupied[w] == t.occupied[w]);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_scan_travels_both_ways),
      cmocka_unit_test(non_finite_numbers_are_refused_but_inf_is_no_return),
      cmocka_unit_test(malformed_scans_are_bad_params),
      cmocka_unit_test(the_stamp_must_fit_the_tick),
      cmocka_unit_test(controller_answers_map_to_verdicts),
      cmocka_unit_test(occupied_bits_travel_both_ways),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
