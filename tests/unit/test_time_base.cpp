// The Mission id rule of the robots' time base (common/time_base.hpp, docs/time-base.md): an id
// at most kMissionIdLeadS ahead of the robot's clock in whole seconds, so one forged id cannot
// lock later missions out.
#include <cstdint>

#include "dfcov/common/time_base.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::mission_id_within_lead;

void ids_up_to_the_lead_are_taken(void** /*state*/) {
  // The simulator's ids count from 1 at t = 0.
  assert_true(mission_id_within_lead(1, 0.0));
  assert_true(mission_id_within_lead(60, 0.0));
  assert_false(mission_id_within_lead(61, 0.0));
  assert_true(mission_id_within_lead(61, 1.0));
  assert_false(mission_id_within_lead(61, 0.999));
  // The launcher's: issue seconds since the epoch (about 3.1e7 s at the end of 2026).
  const double now_s = 31'000'000.5;
  assert_true(mission_id_within_lead(31'000'060u, now_s));
  assert_false(mission_id_within_lead(31'000'061u, now_s));
  assert_true(mission_id_within_lead(1, now_s));  // old ids: the higher-id rule's business
}

void a_forged_id_near_the_top_is_refused(void** /*state*/) {
  assert_false(mission_id_within_lead(0xFFFFFFFFu, 31'000'000.0));
  assert_false(mission_id_within_lead(0xFFFFFFFFu, 0.0));
  // A clock before the epoch (or garbage) counts as 0, not as a huge lead.
  assert_false(mission_id_within_lead(61, -5.0));
  assert_true(mission_id_within_lead(60, -5.0));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ids_up_to_the_lead_are_taken),
      cmocka_unit_test(a_forged_id_near_the_top_is_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
