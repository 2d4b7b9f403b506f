#include "scenario/connectivity_section.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "scenario/field_blame.hpp"
#include "scenario/range_rule.hpp"
#include "scenario/round_timing.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

using ctrl::ConnectivityParams;
using ctrl::ConnectivityRealField;

std::vector<std::string_view> known_keys() {
  std::vector<std::string_view> keys = {"enabled", "rounds_per_period"};
  for (const ConnectivityRealField& row : ctrl::kConnectivityRealFields) keys.emplace_back(row.key);
  return keys;
}

// The row's range and meaning, worded for a message: "must be in [0, 0.99] (the weight ...)".
std::string rule_of(const ConnectivityRealField& row) {
  return "must be " + range_of(row, ctrl::kConnectivityUnbounded) + " (" + row.doc + ")";
}

// Each value is judged alone by the controller in this baseline, where k1 and k3 cannot
// collide: only their order is left for the combined message. Disabled, so that the team
// size is judged apart as well.
ConnectivityParams lenient_baseline() {
  ConnectivityParams p;
  p.enabled = false;
  p.k1 = std::numeric_limits<double>::min();
  p.k3 = ctrl::kConnectivityUnbounded;
  return p;
}

// Returns false when a row was badly typed or out of its range.
bool read_real_rows(const TableView& view, ConnectivityParams& params, FieldOrigins& origins, Diagnostics& diag) {
  const ConnectivityParams baseline = lenient_baseline();
  bool ok = true;
  for (const ConnectivityRealField& row : ctrl::kConnectivityRealFields) {
    const Field<double> field = get_number(view, row.key, Need::optional, diag);
    store(field, params.*row.member, origins, row.key);
    if (!field.value) {
      ok = ok && !field.present;
      continue;
    }
    ConnectivityParams alone = baseline;
    alone.*row.member = *field.value;
    const Status status = ctrl::validate(alone);
    if (!is_ok(status)) {
      report_field(origins.at(row.key), rule_of(row), status, diag);
      ok = false;
    }
  }
  return ok;
}

bool read_rounds(const TableView& view, ConnectivityParams& params, Diagnostics& diag) {
  const Field<std::int64_t> rounds = get_integer(view, "rounds_per_period", Need::optional, diag);
  if (!rounds.value) return !rounds.present;
  ConnectivityParams alone = lenient_baseline();
  const bool fits = *rounds.value >= 0 && *rounds.value <= std::numeric_limits<std::int32_t>::max();
  alone.rounds_per_period = fits ? static_cast<std::int32_t>(*rounds.value) : 0;
  if (is_ok(ctrl::validate(alone))) {
    params.rounds_per_period = alone.rounds_per_period;
    return true;
  }
  diag.error(rounds.origin.place, rounds.origin.path + ": must be an integer in 1.." +
                                      std::to_string(ctrl::kMaxConsensusRounds) +
                                      " (consensus rounds, i.e. message exchanges, per control period), got " +
                                      std::to_string(*rounds.value));
  return false;
}

// Every value is fine alone, so a rejection left is the order of the estimator's gains.
void report_gain_order(const FieldOrigins& origins, Diagnostics& diag) {
  const Origin& k1 = origins.at("k1");
  const Origin& k3 = origins.at("k3");
  if (!k3.omitted) {
    report_field(k3, "must be > k1 (" + k1.value_text + "): the normalisation gain has to outweigh the deflation",
                 Status::invalid_argument, diag);
  } else {
    report_field(k1, "must be < k3 (" + k3.value_text + "): the normalisation gain has to outweigh the deflation",
                 Status::invalid_argument, diag);
  }
}

// Rules that join the table with the team and the radio; they matter only when it is on.
void check_against_team(const ConnectivityParams& params, const Field<bool>& enabled, const FieldOrigins& origins,
                        const ConnectivityContext& context, Diagnostics& diag) {
  if (params.team_size < 2) {
    diag.error(enabled.origin.place, enabled.origin.path + ": connectivity control needs at least 2 agents, the "
                                                           "scenario has " + std::to_string(context.team_size));
  }
  if (!context.comms) return;
  const CommsSpec& comms = *context.comms;
  if (comms.range_m > 0.0 && params.range_m > comms.range_m) {
    report_field(origins.at("range_m"),
                 "must be ≤ comms.range_m (" + format_number(comms.range_m) +
                     " m): the estimator would count links over which no message travels",
                 Status::invalid_argument, diag);
  }
  if (!context.period_s) return;
  const RoundTiming timing = round_timing(*context.period_s, params.rounds_per_period, comms.delay_s);
  // The allowance keeps a timeout written as exactly the age (0.2125 for 17 · 0.0125) valid.
  if (timing.age_on_arrival_s() > params.message_timeout_s * (1.0 + 1e-12)) {
    report_field(origins.at("message_timeout_s"),
                 "must be ≥ " + format_number(timing.age_on_arrival_s()) +
                     " s, the age of a neighbour's state when it arrives (" + std::to_string(timing.delivery_rounds) +
                     " round(s) of period_s / rounds_per_period = " + format_number(timing.round_s) +
                     " s: the next round plus comms.delay_s = " + format_number(comms.delay_s) +
                     " s rounded up to whole rounds); otherwise no state would ever be used",
                 Status::invalid_argument, diag);
  }
}

}  // namespace

std::size_t count_listed_agents(const TableView& root) {
  const toml::node* node = root.find("agents").node;
  const toml::array* agents = node == nullptr ? nullptr : node->as_array();
  return agents == nullptr ? 0 : agents->size();
}

ConnectivityRead read_connectivity(const TableView& view, const ConnectivityContext& context, Diagnostics& diag) {
  ConnectivityRead out;
  out.written = view.present();
  if (!out.written) return out;
  const std::size_t errors_before = diag.count();
  check_keys(view, known_keys(), diag);

  ConnectivityParams params;
  params.team_size = static_cast<std::uint16_t>(std::min<std::size_t>(context.team_size, 65535));
  // R_com is the radio's unless the table says otherwise: one range for both is the usual case.
  if (context.comms && context.comms->range_m > 0.0) params.range_m = context.comms->range_m;

  const Field<bool> enabled = get_bool(view, "enabled", Need::optional, diag);
  if (enabled.value) params.enabled = *enabled.value;
  const bool rounds_ok = read_rounds(view, params, diag);
  FieldOrigins origins;
  const bool rows_ok = read_real_rows(view, params, origins, diag);

  ConnectivityParams off = params;
  off.enabled = false;
  if (rows_ok && rounds_ok && !is_ok(ctrl::validate(off))) report_gain_order(origins, diag);
  if (params.enabled && diag.count() == errors_before) check_against_team(params, enabled, origins, context, diag);
  // The controller is the authority; a rule it applies that none of the above explains.
  if (diag.count() == errors_before && !is_ok(ctrl::validate(params))) {
    diag.error(view.place(), view.path() + ": the controller rejects these parameters (" +
                                 status_name(ctrl::validate(params)) + ')');
  }
  if (diag.count() != errors_before) return out;
  out.params = params;
  return out;
}

}  // namespace dfcov::sim::scenario_read
