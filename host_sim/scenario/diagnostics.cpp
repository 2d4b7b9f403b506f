#include "scenario/diagnostics.hpp"

#include <algorithm>
#include <tuple>

#include "dfcov/edge/one_line.hpp"

namespace dfcov::sim::scenario_read {

void Diagnostics::error(Place where, std::string message) {
  error_in(scenario_file_, where, where, std::move(message));
}

void Diagnostics::error_in(const std::string& file, Place where, Place anchor,
                           std::string message) {
  Entry e;
  e.error.file = file;
  e.error.line = where.line;
  e.error.column = where.column;
  e.error.message = edge::one_line(message);
  e.anchor = anchor;
  e.sequence = entries_.size();
  entries_.push_back(std::move(e));
}

std::vector<ScenarioError> Diagnostics::sorted() const {
  std::vector<const Entry*> order;
  order.reserve(entries_.size());
  for (const Entry& e : entries_) order.push_back(&e);
  // Sections are read in dependency order (world before agents), not file order, so sort.
  std::stable_sort(order.begin(), order.end(), [](const Entry* a, const Entry* b) {
    return std::tie(a->anchor.line, a->anchor.column, a->sequence) <
           std::tie(b->anchor.line, b->anchor.column, b->sequence);
  });
  // A value inherited from [defaults] is read once per agent; its problem is reported once.
  std::vector<ScenarioError> out;
  for (const Entry* e : order) {
    const bool seen = std::any_of(out.begin(), out.end(), [&](const ScenarioError& o) {
      return o.file == e->error.file && o.line == e->error.line &&
             o.column == e->error.column && o.message == e->error.message;
    });
    if (!seen) out.push_back(e->error);
  }
  return out;
}

}  // namespace dfcov::sim::scenario_read
