// AgentLoop's inputs: missions and their rasters, motion capture, the team's messages
// (docs/agent.md, "The loop" and "Rejection rules").
#include <cmath>

#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/base_motion.hpp"
#include "dfcov/agent/conversions.hpp"
#include "dfcov/common/time_base.hpp"
#include "dfcov/controller/task/task_spec.hpp"

namespace dfcov::agent {

namespace {
// Stamps and tick times are sums of periods: equal ones may differ in the last bits.
constexpr double kStampSlack_s = 1e-9;
}  // namespace

void AgentLoop::take_missions(double now_s) {
  while (link_.take(mission_msg_)) {
    const std::uint32_t id = mission_msg_.mission_id;
    // Only a higher id replaces: transient-local history may hand an older mission over again.
    if ((has_mission_ && id <= current_mission_id_) || (has_pending_ && id <= pending_.mission_id)) continue;
    // Ids are issue seconds or small counts: one far ahead is forged or broken, and taking it
    // would refuse every true mission after it (common/time_base.hpp).
    if (!mission_id_within_lead(id, now_s)) {
      ++counters_.missions_ahead;
      verdicts_.count(Verdict::future);
      continue;
    }
    DecodedMission decoded;
    const Status s = decode_mission(mission_msg_, decoded);
    if (!is_ok(s)) {
      ++counters_.missions_rejected;
      mission_fault_ = true;
      continue;
    }
    if (decoded.raster) {
      if (!is_ok(raster_.begin(decoded.mission_id, decoded.grid, decoded.density_tile_count))) {
        ++counters_.missions_rejected;
        mission_fault_ = true;
        continue;
      }
      pending_ = decoded;
      has_pending_ = true;
    } else {
      has_pending_ = false;
      raster_.reset();
      (void)apply_mission(decoded);
    }
  }
  take_density_tiles();
}

// Tiles stay in their inbox until a raster mission is waiting for them: they may arrive
// before their Mission (two topics), and transient-local data is not sent again.
void AgentLoop::take_density_tiles() {
  if (!has_pending_ || !raster_.active()) return;
  while (!raster_.complete() && link_.take(density_msg_)) {
    if (density_msg_.mission_id != pending_.mission_id) continue;
    const Status s = raster_.add(density_msg_.mission_id, density_msg_.tile_col, density_msg_.tile_row,
                                 Span<const float>(density_msg_.values, dfcov_msg_kTileCells));
    if (!is_ok(s)) ++counters_.density_tiles_rejected;
  }
  if (raster_.complete()) {
    has_pending_ = false;
    (void)apply_mission(pending_);
    raster_.reset();
  }
}

bool AgentLoop::apply_mission(const DecodedMission& m) {
  ctrl::AgentConfig config = settings_.robot;
  config.gains = m.gains;
  Status s = controller_.configure(config, m.grid);
  if (is_ok(s)) s = controller_.set_mission(m.mission);
  if (is_ok(s) && m.raster) s = controller_.set_density_raster(raster_.values());
  if (!is_ok(s)) {
    ++counters_.missions_rejected;
    mission_fault_ = true;
    has_mission_ = false;
    return false;
  }
  has_mission_ = true;
  mission_fault_ = false;
  current_mission_id_ = m.mission_id;
  time_varying_ = ctrl::is_time_varying(m.mission.task.kind);
  ++counters_.missions_applied;
  return true;
}

void AgentLoop::take_mocap(double latest_s) {
  dfcov_msg_MocapPose m{};
  while (link_.take(m)) {
    if (m.agent_id != settings_.agent_id) continue;  // the link filters already; be sure
    if (!all_finite(m)) {
      verdicts_.count(Verdict::not_finite);
      continue;
    }
    // A fix from the future would never be used (sense_pose wants this tick's) and, kept as
    // the newest, would make every true fix after it look stale: one bad sample would switch
    // motion capture off for good.
    if (m.time_s > latest_s + kStampSlack_s) {
      verdicts_.count(Verdict::future);
      continue;
    }
    if (fix_fresh_ && m.time_s <= fix_time_s_) {
      verdicts_.count(Verdict::stale);
      continue;
    }
    fix_ = from_msg(m);
    fix_time_s_ = m.time_s;
    fix_fresh_ = true;
  }
}

Pose AgentLoop::sense_pose(double t_s) {
  // The fix of this step (lockstep: stamped t_k; monotonic: not older than one period).
  const bool use_fix = fix_fresh_ && std::fabs(fix_time_s_ - t_s) <= 0.5 * settings_.period_s + 1e-9;
  const bool late_fix = fix_fresh_ && !use_fix && settings_.clock == ClockKind::monotonic &&
                        t_s - fix_time_s_ <= settings_.period_s && fix_time_s_ <= t_s;
  if (use_fix || late_fix) {
    fix_fresh_ = false;
    ++counters_.mocap_fixes;
    odometry_ = fix_;
    if (!settings_.can.ideal()) (void)base_.reset_odometry(fix_);
    return fix_;
  }
  ++counters_.odometry_ticks;
  return settings_.can.ideal() ? odometry_ : base_.odometry();
}

bool AgentLoop::sense_velocity(double t_s) {
  if (settings_.can.ideal()) {
    velocity_ = odometry_velocity_;
    return true;
  }
  // Rotated by the tick's heading (a fix's, when there is one), so velocity and pose agree.
  ctrl::Velocity v;
  if (!is_ok(base_world_velocity(base_, pose_.theta_rad, t_s, v))) {
    velocity_ = ctrl::Velocity{};
    return false;
  }
  velocity_ = v;
  return true;
}

// The sensor's sweeps, placed at the tick's pose. In lockstep the scan of step k arrives with
// its clock, stamped t_k, and the pose is that of t_k; in monotonic mode a scan up to a period
// old is still placed at the tick's pose, off by at most one period's travel. Before a mission
// there is no memory to feed: the inbox is drained unread.
void AgentLoop::take_scans(double now_s) {
  const bool monotonic = settings_.clock == ClockKind::monotonic;
  ScanWindow window{settings_.agent_id, last_scan_s_, now_s,
                    (monotonic ? 1.0 : 0.5) * settings_.period_s + kStampSlack_s,
                    0.5 * settings_.period_s + kStampSlack_s};
  while (link_.take(scan_msg_)) {
    if (!has_mission_) continue;
    Verdict v = scan_verdict(scan_msg_, window);
    if (v == Verdict::accepted) {
      from_msg(scan_msg_, pose_, scan_);
      v = scan_verdict(controller_.receive_scan(scan_));
    }
    if (v == Verdict::accepted) {
      last_scan_s_ = scan_msg_.time_s;
      window.last_scan_s = last_scan_s_;
      ++counters_.scans_used;
    }
    verdicts_.count(v);
  }
}

void AgentLoop::take_estops() {
  dfcov_msg_EStop e{};
  while (link_.take(e)) {
    if (e.target_id == settings_.agent_id) {
      estop_own_ = wire_bool(e.engaged);
    } else if (e.target_id == dfcov_msg_kEStopEveryRobot) {
      estop_every_ = wire_bool(e.engaged);
    }
  }
}

void AgentLoop::take_neighbours(double now_s) {
  dfcov_msg_AgentDescriptor descriptor{};
  while (link_.take(descriptor)) verdicts_.count(table_.add_descriptor(from_msg(descriptor), now_s));
  dfcov_msg_AgentPose pose{};
  while (link_.take(pose)) verdicts_.count(table_.add_pose(from_msg(pose), now_s));
}

// After the tick, as the in-process runner delivers them: the estimate is at now_s then, and
// a sample stamped now_s is not "after the estimate" (which it rejects). Samples, tiles and
// claims matter only to the time-varying tasks; otherwise they are drained unread.
void AgentLoop::take_coverage(double now_s) {
  dfcov_msg_CoverageSample sample{};
  while (link_.take(sample)) {
    if (!time_varying_) continue;
    Verdict v = all_finite(sample) ? table_.admit_sample(sample.source_id, sample.time_s, now_s) : Verdict::not_finite;
    if (v == Verdict::accepted) {
      const ctrl::CoverageSample s = from_msg(sample);
      if (!is_ok(ctrl::validate(s.adf.params)) || !(s.hold_s > 0.0)) {
        v = Verdict::bad_params;
      } else {
        const ctrl::SampleOutcome outcome = controller_.receive_sample(s);
        if (outcome == ctrl::SampleOutcome::stale) v = Verdict::stale;
        if (outcome == ctrl::SampleOutcome::rejected) v = Verdict::bad_params;
      }
    }
    verdicts_.count(v);
  }
  while (link_.take(tile_msg_)) {
    if (!time_varying_) continue;
    Verdict v = all_finite(tile_msg_) ? table_.admit(tile_msg_.source_id, tile_msg_.time_s, now_s) : Verdict::not_finite;
    if (v == Verdict::accepted) {
      from_msg(tile_msg_, tile_);
      if (!is_ok(controller_.receive_tile(tile_))) v = Verdict::bad_params;
    }
    verdicts_.count(v);
  }
  dfcov_msg_WaypointClaim claim{};
  while (link_.take(claim)) {
    if (!time_varying_) continue;
    Verdict v = all_finite(claim) ? table_.admit_claim(claim.source_id, claim.time_s, now_s) : Verdict::not_finite;
    if (v == Verdict::accepted && !is_ok(controller_.receive_claim(from_msg(claim)))) v = Verdict::bad_params;
    verdicts_.count(v);
  }
}

}  // namespace dfcov::agent
