#include "dfcov/agent/neighbour_table.hpp"

#include <cmath>

namespace dfcov::agent {

namespace {

bool finite_adf(const ctrl::AdfParams& a) {
  return std::isfinite(a.amplitude) && std::isfinite(a.sigma_x_m) && std::isfinite(a.sigma_y_m) &&
         std::isfinite(a.fov_slope_per_m) && std::isfinite(a.fov_angle_rad) && std::isfinite(a.radius_m) &&
         std::isfinite(a.window_sigmas);
}

}  // namespace

Verdict check_stamp(const TableParams& params, double time_s, double now_s) {
  if (!std::isfinite(time_s)) return Verdict::not_finite;
  // A microsecond of slack: t_k = k·T computed by two programs may differ in the last bit.
  constexpr double kSlack_s = 1e-6;
  if (time_s > now_s + params.period_s + params.clock_disagreement_s + kSlack_s) return Verdict::future;
  if (time_s < now_s - params.timeout_s - kSlack_s) return Verdict::too_old;
  return Verdict::accepted;
}

Status NeighbourTable::configure(const TableParams& params) {
  const bool ok = std::isfinite(params.period_s) && params.period_s > 0.0 && std::isfinite(params.timeout_s) &&
                  params.timeout_s > 0.0 && std::isfinite(params.forget_after_s) &&
                  params.forget_after_s >= params.timeout_s && std::isfinite(params.range_m) &&
                  params.range_m >= 0.0 && std::isfinite(params.clock_disagreement_s) &&
                  params.clock_disagreement_s >= 0.0 && is_ok(ctrl::validate(params.stranger_limits));
  if (!ok) return Status::invalid_argument;
  params_ = params;
  clear();
  return Status::ok;
}

void NeighbourTable::clear() {
  entries_.clear();
  strangers_.clear();
  states_.clear();
}

void NeighbourTable::note_stranger(const NeighbourPose& p, double now_s) {
  if (check_stamp(params_, p.time_s, now_s) != Verdict::accepted) return;
  NeighbourPose* slot = nullptr;
  for (NeighbourPose& s : strangers_) {
    if (s.id != p.id) continue;
    if (p.time_s <= s.time_s) return;  // time only moves forward, as for known agents
    slot = &s;
  }
  if (slot == nullptr && is_ok(strangers_.push_back(p))) return;
  if (slot == nullptr) {
    slot = strangers_.begin();
    for (NeighbourPose& s : strangers_) slot = s.time_s < slot->time_s ? &s : slot;
  }
  *slot = p;
}

void NeighbourTable::forget_stranger(std::uint16_t id) {
  for (std::size_t i = 0; i < strangers_.size(); ++i) {
    if (strangers_[i].id != id) continue;
    strangers_[i] = strangers_[strangers_.size() - 1];
    strangers_.pop_back();
    return;
  }
}

NeighbourTable::Entry* NeighbourTable::find(std::uint16_t id) {
  for (Entry& e : entries_) {
    if (e.descriptor.id == id) return &e;
  }
  return nullptr;
}

const NeighbourTable::Entry* NeighbourTable::find(std::uint16_t id) const {
  for (const Entry& e : entries_) {
    if (e.descriptor.id == id) return &e;
  }
  return nullptr;
}

const NeighbourDescriptor* NeighbourTable::descriptor(std::uint16_t id) const {
  const Entry* e = find(id);
  return e == nullptr ? nullptr : &e->descriptor;
}

Verdict NeighbourTable::add_descriptor(const NeighbourDescriptor& d, double now_s) {
  if (d.id == params_.own_id) return Verdict::own_id;
  if (!finite_adf(d.adf) || !std::isfinite(d.max_speed_mps) || !std::isfinite(d.max_turn_radps) ||
      !std::isfinite(d.collision_radius_m) || !std::isfinite(d.comms_radius_m)) {
    return Verdict::not_finite;
  }
  // Robots with mass are neighbours like any other: the guards use only their speed bound.
  const bool dynamics_ok = d.dynamics == ctrl::DynamicsKind::single_integrator ||
                           d.dynamics == ctrl::DynamicsKind::unicycle ||
                           d.dynamics == ctrl::DynamicsKind::double_integrator ||
                           d.dynamics == ctrl::DynamicsKind::dynamic_unicycle;
  // The guards need a real speed bound of every neighbour (docs/framework.md §9.1).
  if (!is_ok(ctrl::validate(d.adf)) || !dynamics_ok || d.max_speed_mps <= 0.0 || d.max_turn_radps <= 0.0 ||
      d.collision_radius_m < 0.0 || d.comms_radius_m < 0.0) {
    return Verdict::bad_params;
  }
  forget_stranger(d.id);  // known from now on; its next pose makes it a neighbour
  if (Entry* e = find(d.id)) {
    e->descriptor = d;  // a restarted neighbour may bring other parameters
    return Verdict::accepted;
  }
  Entry entry;
  entry.descriptor = d;
  entry.added_s = now_s;
  if (is_ok(entries_.push_back(entry))) return Verdict::accepted;
  // Full: the slot of the agent silent longest goes to the newcomer, if that one has been
  // silent for forget_after_s (it is no longer given to the controller anyway). So descriptors
  // of agents that never speak cannot keep real neighbours out for good; a forgotten agent that
  // speaks again comes back with its next descriptor (every agent repeats its own).
  Entry* oldest = nullptr;
  double oldest_heard_s = now_s - params_.forget_after_s;
  for (Entry& e : entries_) {
    const double heard_s = e.has_pose ? e.pose.time_s : e.added_s;
    if (heard_s < oldest_heard_s) {
      oldest_heard_s = heard_s;
      oldest = &e;
    }
  }
  if (oldest == nullptr) return Verdict::table_full;
  *oldest = entry;
  ++evictions_;
  return Verdict::accepted;
}

Verdict NeighbourTable::add_pose(const NeighbourPose& p, double now_s) {
  if (!std::isfinite(p.time_s) || !is_finite(p.pose)) return Verdict::not_finite;
  if (p.id == params_.own_id) return Verdict::own_id;
  Entry* e = find(p.id);
  if (e == nullptr) {
    note_stranger(p, now_s);
    return Verdict::unknown_id;
  }
  if (e->has_pose && p.time_s <= e->pose.time_s) return Verdict::stale;
  const Verdict stamp = check_stamp(params_, p.time_s, now_s);
  if (stamp != Verdict::accepted) return stamp;
  e->pose = p;
  e->has_pose = true;
  return Verdict::accepted;
}

bool NeighbourTable::in_range(const Pose& pose) const {
  if (params_.range_m <= 0.0) return true;
  const double dx = pose.x_m - own_pose_.x_m;
  const double dy = pose.y_m - own_pose_.y_m;
  return dx * dx + dy * dy <= params_.range_m * params_.range_m;
}

Verdict NeighbourTable::admit(std::uint16_t id, double time_s, double now_s) const {
  if (!std::isfinite(time_s)) return Verdict::not_finite;
  if (id == params_.own_id) return Verdict::own_id;
  const Entry* e = find(id);
  if (e == nullptr) return Verdict::unknown_id;
  const Verdict stamp = check_stamp(params_, time_s, now_s);
  if (stamp != Verdict::accepted) return stamp;
  // Without a pose there is no position to judge the range by: the radio carried it, use it.
  if (e->has_pose && !in_range(e->pose.pose)) return Verdict::out_of_range;
  return Verdict::accepted;
}

Verdict NeighbourTable::admit_sample(std::uint16_t id, double time_s, double now_s) {
  const Verdict v = admit(id, time_s, now_s);
  if (v != Verdict::accepted) return v;
  Entry* e = find(id);
  if (e == nullptr) return Verdict::unknown_id;
  if (e->has_sample && time_s <= e->last_sample_s) return Verdict::stale;
  e->has_sample = true;
  e->last_sample_s = time_s;
  return Verdict::accepted;
}

Verdict NeighbourTable::admit_claim(std::uint16_t id, double time_s, double now_s) {
  const Verdict v = admit(id, time_s, now_s);
  if (v != Verdict::accepted) return v;
  Entry* e = find(id);
  if (e == nullptr) return Verdict::unknown_id;
  if (e->has_claim && time_s <= e->last_claim_s) return Verdict::stale;
  e->has_claim = true;
  e->last_claim_s = time_s;
  return Verdict::accepted;
}

Span<const ctrl::NeighbourState> NeighbourTable::neighbours(double now_s) {
  states_.clear();
  for (const Entry& e : entries_) {
    if (!e.has_pose) continue;
    const double age_s = now_s - e.pose.time_s;
    if (age_s > params_.forget_after_s) continue;
    if (!in_range(e.pose.pose)) continue;
    ctrl::NeighbourState s;
    s.id = e.descriptor.id;
    s.adf.params = e.descriptor.adf;
    s.adf.pose = e.pose.pose;
    s.covering = age_s <= params_.timeout_s;
    // The guards widen the neighbour by how far it may have moved since its pose was taken,
    // by either robot's clock.
    s.age_s = (age_s > 0.0 ? age_s : 0.0) + params_.clock_disagreement_s;
    s.limits = ctrl::Limits{e.descriptor.max_speed_mps, e.descriptor.max_turn_radps};
    (void)states_.push_back(s);  // capacity of entries_ and strangers_ together: cannot fail
  }
  for (const NeighbourPose& p : strangers_) {
    const double age_s = now_s - p.time_s;
    if (age_s > params_.timeout_s || !in_range(p.pose)) continue;
    ctrl::NeighbourState s;
    s.id = p.id;
    s.adf.pose = p.pose;  // default ADF parameters: it covers nothing
    s.covering = false;
    s.age_s = (age_s > 0.0 ? age_s : 0.0) + params_.clock_disagreement_s;
    s.limits = params_.stranger_limits;
    (void)states_.push_back(s);
  }
  return states_.view();
}

}  // namespace dfcov::agent
