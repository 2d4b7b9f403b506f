// decode_mission (firmware/agent/mission_decoder.hpp): every field of dfcov_msg_Mission lands in
// the controller's TaskSpec / CostParams / Gains / GridSpec, and malformed missions are refused.
#include <cmath>
#include <limits>

#include "agent_test_support.hpp"
#include "dfcov/agent/mission_decoder.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::agent::decode_mission;
using dfcov::agent::DecodedMission;
namespace ctrl = dfcov::ctrl;

void fields_map_one_to_one(void** /*state*/) {
  dfcov_msg_Mission m = dfcov::test::mission_msg(9, 4);
  m.required_coverage = 2.5;
  m.decay_rate_per_s = -0.1;
  m.error_kind = 1;
  m.relative_offset = 0.5;
  m.penalty_exponent = 4;
  m.gain_coverage = 2.0;
  m.gain_collision = 3.0;
  m.gain_waypoint = 0.5;
  m.origin_x_m = -5.0;
  m.origin_y_m = 1.0;
  m.cell_m = 0.25;
  m.cols = 40;
  m.rows = 30;
  DecodedMission d;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), 0);
  assert_int_equal(d.mission_id, 9);
  assert_int_equal(static_cast<int>(d.mission.task.kind), static_cast<int>(ctrl::TaskKind::persistent));
  assert_close(d.mission.task.required_coverage, 2.5, 0.0, 0.0);
  assert_close(d.mission.task.decay_rate_per_s, -0.1, 0.0, 0.0);
  assert_int_equal(static_cast<int>(d.mission.cost.error_kind), static_cast<int>(ctrl::ErrorKind::relative));
  assert_close(d.mission.cost.relative_offset, 0.5, 0.0, 0.0);
  assert_int_equal(d.mission.cost.penalty_exponent, 4);
  assert_close(d.gains.coverage, 2.0, 0.0, 0.0);
  assert_close(d.gains.collision, 3.0, 0.0, 0.0);
  assert_close(d.gains.waypoint, 0.5, 0.0, 0.0);
  assert_close(d.grid.origin_x_m, -5.0, 0.0, 0.0);
  assert_close(d.grid.origin_y_m, 1.0, 0.0, 0.0);
  assert_close(d.grid.cell_m, 0.25, 0.0, 0.0);
  assert_int_equal(d.grid.cols, 40);
  assert_int_equal(d.grid.rows, 30);
  assert_false(d.raster);
}

void targets_and_sinusoid_and_raster(void** /*state*/) {
  dfcov_msg_Mission m = dfcov::test::mission_msg(3, 2);
  m.target_count = 2;
  m.targets[0].x_m = 1.0;
  m.targets[0].y_m = 2.0;
  m.targets[0].descriptor = dfcov::test::peer_descriptor(0).adf;
  m.targets[1] = m.targets[0];
  m.targets[1].x_m = 4.0;
  DecodedMission d;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), 0);
  assert_int_equal(d.mission.task.targets.size(), 2);
  assert_close(d.mission.task.targets[1].x_m, 4.0, 0.0, 0.0);
  assert_close(d.mission.task.targets[0].y_m, 2.0, 0.0, 0.0);

  m = dfcov::test::mission_msg(4, 1);
  m.sinusoid_amplitude = 0.25;
  m.sinusoid_wavenumber_per_m = 0.5;
  m.sinusoid_offset = 2.0;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), 0);
  assert_close(d.mission.task.sinusoid.wavenumber_per_m, 0.5, 0.0, 0.0);
  assert_close(d.mission.task.sinusoid.offset, 2.0, 0.0, 0.0);
  assert_false(d.raster);

  m.density_source = 1;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), static_cast<int>(Status::invalid_argument));  // no tiles
  m.density_tile_count = 4;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), 0);
  assert_true(d.raster);
  assert_int_equal(d.density_tile_count, 4);
}

void malformed_missions_are_refused(void** /*state*/) {
  DecodedMission d;
  d.mission_id = 77;
  dfcov_msg_Mission m = dfcov::test::mission_msg(1, 0);
  m.gain_collision = std::numeric_limits<double>::quiet_NaN();
  assert_int_equal(static_cast<int>(decode_mission(m, d)), static_cast<int>(Status::not_finite));
  m = dfcov::test::mission_msg(1, 9);
  assert_int_equal(static_cast<int>(decode_mission(m, d)), static_cast<int>(Status::invalid_argument));
  m = dfcov::test::mission_msg(1, 0);
  m.uniform_level = -1.0;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), static_cast<int>(Status::invalid_argument));
  m = dfcov::test::mission_msg(1, 0);
  m.gain_coverage = -1.0;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), static_cast<int>(Status::invalid_argument));
  m = dfcov::test::mission_msg(1, 0);
  m.cols = 1000;
  m.rows = 1000;  // beyond kMaxMapCells
  assert_int_not_equal(static_cast<int>(decode_mission(m, d)), 0);
  m = dfcov::test::mission_msg(1, 2);
  m.target_count = 17;
  assert_int_equal(static_cast<int>(decode_mission(m, d)), static_cast<int>(Status::capacity_exceeded));
  m = dfcov::test::mission_msg(1, 0);
  m.penalty_exponent = 1;
  assert_int_not_equal(static_cast<int>(decode_mission(m, d)), 0);
  assert_int_equal(d.mission_id, 77);  // refused missions leave the output alone
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fields_map_one_to_one),
      cmocka_unit_test(targets_and_sinusoid_and_raster),
      cmocka_unit_test(malformed_missions_are_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
