// dflaunch's mission id rule (host_sim/launcher/mission_id_choice.hpp) and its roster of the
// robots heard (robot_roster.hpp), exact values: id = max(floor(now), highest seen + 1), refused
// more than kMissionIdLeadS − 5 s ahead of now; a reported id a robot could not have taken is
// not counted.
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "dfcov/common/time_base.hpp"
#include "launcher/mission_id_choice.hpp"
#include "launcher/robot_roster.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::launcher::choose_mission_id;
using dfcov::launcher::MissionIdChoice;
using dfcov::launcher::plausible_reported_id;
using dfcov::launcher::RobotRoster;

void the_refusal_lead_leaves_five_seconds(void** /*state*/) {
  assert_true(dfcov::launcher::refuse_lead_s() == dfcov::kMissionIdLeadS - 5.0);
  assert_true(dfcov::launcher::refuse_lead_s() == 55.0);
}

void nothing_seen_takes_the_issue_second(void** /*state*/) {
  const MissionIdChoice c = choose_mission_id(31234567.8, std::nullopt);
  assert_true(c.ok);
  assert_int_equal(c.id, 31234567u);
  assert_true(c.refusal.empty());
  assert_int_equal(choose_mission_id(31234567.0, std::nullopt).id, 31234567u);
}

void an_older_id_seen_does_not_matter(void** /*state*/) {
  const MissionIdChoice c = choose_mission_id(31234567.8, 31234000u);
  assert_true(c.ok);
  assert_int_equal(c.id, 31234567u);
  assert_int_equal(choose_mission_id(31234567.8, 31234566u).id, 31234567u);
}

void the_same_second_seen_goes_one_higher(void** /*state*/) {
  // A restart within the second of the last id, or two retasks in one second.
  const MissionIdChoice c = choose_mission_id(31234567.8, 31234567u);
  assert_true(c.ok);
  assert_int_equal(c.id, 31234568u);
}

void a_higher_id_seen_is_followed(void** /*state*/) {
  // A robot runs an id 30 s ahead (an earlier launcher's clock was ahead): one above it.
  const MissionIdChoice c = choose_mission_id(31234567.8, 31234597u);
  assert_true(c.ok);
  assert_int_equal(c.id, 31234598u);
}

void the_lead_limit_is_inclusive(void** /*state*/) {
  // 55 s ahead exactly is published; a hair more is not.
  MissionIdChoice c = choose_mission_id(1000.0, 1054u);
  assert_true(c.ok);
  assert_int_equal(c.id, 1055u);
  c = choose_mission_id(1000.5, 1054u);
  assert_true(c.ok);
  assert_int_equal(c.id, 1055u);
  c = choose_mission_id(999.75, 1054u);
  assert_false(c.ok);
  assert_int_equal(c.id, 1055u);
  c = choose_mission_id(1000.0, 1055u);
  assert_false(c.ok);
  assert_int_equal(c.id, 1056u);
  assert_true(c.refusal.find("1056") != std::string::npos);
  assert_true(c.refusal.find("refuse") != std::string::npos);
  // 57 s ahead seen (the process test's case): refused.
  assert_false(choose_mission_id(31234567.2, 31234567u + 57u).ok);
}

void a_clock_that_cannot_number_is_refused(void** /*state*/) {
  assert_false(choose_mission_id(-5.0, std::nullopt).ok);  // before 2026
  assert_false(choose_mission_id(0.5, std::nullopt).ok);   // id 0 means "none"
  assert_false(choose_mission_id(std::nan(""), std::nullopt).ok);
  assert_false(choose_mission_id(std::numeric_limits<double>::infinity(), std::nullopt).ok);
  assert_false(choose_mission_id(4294967296.0, std::nullopt).ok);
  assert_true(choose_mission_id(1.0, std::nullopt).ok);
  assert_int_equal(choose_mission_id(1.0, std::nullopt).id, 1u);
  const MissionIdChoice c = choose_mission_id(4294967290.0, std::numeric_limits<std::uint32_t>::max());
  assert_false(c.ok);
  assert_true(c.refusal.find("no higher id") != std::string::npos);
}

void a_reported_id_beyond_the_robots_lead_is_implausible(void** /*state*/) {
  assert_true(plausible_reported_id(1060u, 1000.0));
  assert_false(plausible_reported_id(1061u, 1000.0));
  assert_true(plausible_reported_id(1u, 1000.0));
  // In whole seconds of the clock, as a robot judges it (common/time_base.hpp).
  assert_true(plausible_reported_id(1060u, 1000.9));
  assert_false(plausible_reported_id(1061u, 1000.9));
}

void the_roster_keeps_the_highest_plausible_id(void** /*state*/) {
  RobotRoster roster;
  assert_false(roster.highest_reported().has_value());
  assert_string_equal(roster.report(0.0).c_str(), "no robot heard");
  assert_true(roster.heard(3, 0, 10.0, 1000.0).empty());  // no mission yet
  assert_false(roster.highest_reported().has_value());
  assert_true(roster.heard(1, 990, 10.0, 1000.0).empty());
  assert_true(roster.heard(2, 1020, 10.1, 1000.0).empty());
  assert_int_equal(*roster.highest_reported(), 1020u);
  // Forged (or a clock far ahead): warned once, not counted.
  const std::string warning = roster.heard(5, 2000000000u, 10.2, 1000.0);
  assert_true(warning.find("robot 5") != std::string::npos);
  assert_true(warning.find("not counted") != std::string::npos);
  assert_true(roster.heard(5, 2000000000u, 10.3, 1000.0).empty());
  assert_int_equal(*roster.highest_reported(), 1020u);
  // A robot back to a lower id: the highest ever seen stays.
  assert_true(roster.heard(2, 995, 10.4, 1000.0).empty());
  assert_int_equal(*roster.highest_reported(), 1020u);
  assert_string_equal(roster.report(11.0).c_str(),
                      "4 robots heard: 1 runs 990, 2 runs 995, 3 runs none, 5 runs 2000000000");
  // Silent for longer than kSilentAfter_s (3 s): left out of the report, its id kept.
  assert_string_equal(roster.report(13.2).c_str(), "2 robots heard: 2 runs 995, 5 runs 2000000000");
  assert_string_equal(roster.report(100.0).c_str(), "no robot heard");
  assert_int_equal(*roster.highest_reported(), 1020u);
  RobotRoster one;
  (void)one.heard(7, 42, 0.0, 1000.0);
  assert_string_equal(one.report(0.0).c_str(), "1 robot heard: 7 runs 42");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_refusal_lead_leaves_five_seconds),
      cmocka_unit_test(nothing_seen_takes_the_issue_second),
      cmocka_unit_test(an_older_id_seen_does_not_matter),
      cmocka_unit_test(the_same_second_seen_goes_one_higher),
      cmocka_unit_test(a_higher_id_seen_is_followed),
      cmocka_unit_test(the_lead_limit_is_inclusive),
      cmocka_unit_test(a_clock_that_cannot_number_is_refused),
      cmocka_unit_test(a_reported_id_beyond_the_robots_lead_is_implausible),
      cmocka_unit_test(the_roster_keeps_the_highest_plausible_id),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
