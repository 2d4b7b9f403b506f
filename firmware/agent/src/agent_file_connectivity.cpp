#include "agent_file_connectivity.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace dfcov::agent::detail {

namespace {

constexpr const char* kTable = "connectivity";
// The keys that are not real-valued rows of the table.
constexpr const char* kEnabled = "enabled";
constexpr const char* kLeader = "leader";
constexpr const char* kTeamSize = "team_size";
constexpr const char* kRounds = "rounds_per_period";

bool within(const ctrl::ConnectivityRealField& f, double v) {
  const bool above_min = f.min_open ? v > f.min : v >= f.min;
  return above_min && v <= f.max;
}

const ctrl::ConnectivityRealField& row_of(double ctrl::ConnectivityParams::*member) {
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) {
    if (f.member == member) return f;
  }
  return ctrl::kConnectivityRealFields[0];  // every member of the struct has a row
}

std::string qualified(const char* key) { return Reader::qualified(kTable, key); }

}  // namespace

void read_connectivity(Reader& r, const toml::table* table, ctrl::ConnectivityParams& out) {
  if (table == nullptr) return;
  std::vector<std::string> keys = {kEnabled, kLeader, kTeamSize, kRounds};
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) keys.emplace_back(f.key);
  r.check_keys(*table, kTable, keys);
  r.boolean(table, kTable, kEnabled, out.enabled);
  r.boolean(table, kTable, kLeader, out.leader);
  std::int64_t n = 0;
  if (r.integer(table, kTable, kTeamSize, 0, 65535, n)) out.team_size = static_cast<std::uint16_t>(n);
  if (r.integer(table, kTable, kRounds, 1, ctrl::kMaxConsensusRounds, n)) {
    out.rounds_per_period = static_cast<std::int32_t>(n);
  }
  for (const ctrl::ConnectivityRealField& f : ctrl::kConnectivityRealFields) {
    double v = 0.0;
    const toml::node* node = r.finite_number(table, kTable, f.key, v);
    if (node == nullptr) continue;
    if (!within(f, v)) {
      r.error_at(node->source(), "'" + qualified(f.key) + "' must be " + bounds_of(f, ctrl::kConnectivityUnbounded) + " (" + f.doc + "), got " +
                                     text_of(v));
      continue;
    }
    out.*f.member = v;
  }
}

void check_connectivity(Reader& r, const toml::table* table, std::uint16_t agent_id,
                        const ctrl::ConnectivityParams& p) {
  const auto report = [&](const char* key, const std::string& message) {
    const toml::node* node = r.node_of(table, key);
    if (node == nullptr && table != nullptr) node = table;
    if (node != nullptr) {
      r.error_at(node->source(), message);
    } else {
      r.error_in_file(message);
    }
  };
  if (p.enabled && p.team_size < 2) {
    report(kTeamSize, "'" + qualified(kTeamSize) + "' (the team's size N, >= 2) is required when " +
                          qualified(kEnabled) + " = true");
    return;
  }
  if (p.enabled && agent_id == 0) {
    report(kEnabled, "agent_id 0 cannot take part in connectivity: the λ2 estimator needs ids >= 1");
    return;
  }
  const ctrl::ConnectivityRealField& k1 = row_of(&ctrl::ConnectivityParams::k1);
  const ctrl::ConnectivityRealField& k3 = row_of(&ctrl::ConnectivityParams::k3);
  if (p.k1 >= p.k3) {
    report(k1.key, "'" + qualified(k1.key) + "' must be below " + qualified(k3.key) +
                       " (the estimator's normalisation must dominate its deflation, docs/framework.md §12)");
    return;
  }
  const Status s = ctrl::validate(p);
  if (!is_ok(s)) report(kEnabled, std::string("the [connectivity] parameters are rejected (") + status_name(s) + ")");
}

}  // namespace dfcov::agent::detail
