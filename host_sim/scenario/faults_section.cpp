#include "scenario/faults_section.hpp"

#include <algorithm>

#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

bool has_agent(const AgentsRead& agents, std::int64_t id) {
  return std::any_of(agents.agents.begin(), agents.agents.end(),
                     [&](const AgentSpec& a) { return a.config.id == id; });
}

}  // namespace

std::vector<FaultSpec> read_faults(const TableView& root, const AgentsRead& agents,
                                   std::optional<double> duration_s, Diagnostics& diag) {
  std::vector<FaultSpec> out;
  const TableView::Found found = root.find("faults");
  if (found.node == nullptr) return out;
  const toml::array* faults = found.node->as_array();
  if (faults == nullptr) {
    diag.error(place_of(*found.node), "faults: expected an array of tables ([[faults]]), got " +
                                          std::string(type_phrase(found.node->type())));
    return out;
  }
  for (std::size_t i = 0; i < faults->size(); ++i) {
    const toml::node& node = *faults->get(i);
    const std::string path = index_path("faults", i);
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      diag.error(place_of(node), path + ": expected a table, got " + type_phrase(node.type()));
      continue;
    }
    const TableView fault(*table, path);
    check_keys(fault, {"kind", "agent", "at_s"}, diag);
    FaultSpec spec;
    // One kind today; it is still required so that a file stays unambiguous when more come.
    const Field<std::size_t> kind = get_choice(fault, "kind", {"agent_stops"}, Need::required, diag);
    if (kind.value) spec.kind = static_cast<FaultKind>(*kind.value);

    const Field<std::int64_t> agent = get_integer(fault, "agent", Need::required, diag);
    if (agent.value) {
      if (agents.ids_complete && !has_agent(agents, *agent.value)) {
        diag.error(agent.origin.place,
                   agent.origin.path + ": no agent has id " + std::to_string(*agent.value));
      } else if (*agent.value >= 0 && *agent.value <= 65535) {
        spec.agent_id = static_cast<std::uint16_t>(*agent.value);
      }
    }

    const Field<double> at = get_number(fault, "at_s", Need::required, diag);
    if (at.value) {
      spec.at_s = *at.value;
      if (duration_s && !(*at.value >= 0.0 && *at.value <= *duration_s)) {
        diag.error(at.origin.place, at.origin.path + ": must be within [0, " + format_number(*duration_s) +
                                        "] s (time.duration_s), got " + format_number(*at.value));
      }
    }
    out.push_back(spec);
  }
  return out;
}

}  // namespace dfcov::sim::scenario_read
