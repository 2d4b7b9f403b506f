// AgentStatus.drives from the agent's base (agent/drive_status.hpp): none without a configured
// base (ideal actuation), else one entry per axis in wheel order with its node id, state, fault
// reason and error bits.
#include "dfcov/agent/drive_status.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using namespace dfcov;

drive::RobotBase differential_base(double bringup_timeout_s) {
  drive::BaseGeometry g;
  g.kind = drive::BaseKind::differential;
  g.wheel_radius_m = 0.05;
  g.track_width_m = 0.3;
  drive::AxisConfig axes[2];
  axes[0].node_id = 7;
  axes[1].node_id = 3;
  for (drive::AxisConfig& a : axes) {
    a.bringup_timeout_s = bringup_timeout_s;
    a.max_speed_revps = 4.0;
    a.watchdog_policy = drive::WatchdogPolicy::trust_drive_config;  // a timeout is then bringup_timeout
  }
  drive::RobotBase base;
  assert_status(base.configure(g, Span<const drive::AxisConfig>(axes, 2)), Status::ok);
  return base;
}

void no_base_no_drives(void** /*state*/) {
  const drive::RobotBase base;
  dfcov_msg_AgentStatus status{};
  status.drive_count = 9;  // whatever was there is replaced
  agent::fill_drive_status(base, status);
  assert_int_equal(status.drive_count, 0);
  assert_int_equal(status.drives[0].node_id, 0);
}

void every_axis_in_wheel_order(void** /*state*/) {
  drive::RobotBase base = differential_base(0.5);
  dfcov_msg_AgentStatus status{};
  agent::fill_drive_status(base, status);
  assert_int_equal(status.drive_count, 2);
  assert_int_equal(status.drives[0].node_id, 7);
  assert_int_equal(status.drives[1].node_id, 3);
  assert_int_equal(status.drives[0].state, static_cast<int>(drive::AxisState::off));

  assert_status(base.start(0.0), Status::ok);
  agent::fill_drive_status(base, status);
  assert_int_equal(status.drives[1].state, static_cast<int>(drive::AxisState::bringing_up));

  // No drive ever answers: bring-up times out, and the status says why.
  drive::FrameOutbox outbox;
  (void)base.poll(1.0, outbox);
  agent::fill_drive_status(base, status);
  for (int i = 0; i < 2; ++i) {
    assert_int_equal(status.drives[i].state, static_cast<int>(drive::AxisState::faulted));
    assert_int_equal(status.drives[i].fault_reason, static_cast<int>(drive::FaultReason::bringup_timeout));
    assert_int_equal(status.drives[i].axis_error, 0);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(no_base_no_drives),
      cmocka_unit_test(every_axis_in_wheel_order),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
