#include "runner/sent_values.hpp"

#include <algorithm>

namespace dfcov::sim {

void SentValues::sent(const ctrl::AgentController& agent) {
  last_ = 1 - last_;
  Copy& copy = copies_[last_];
  ctrl::EvaluatedAdf now;
  copy.known = agent.last_own_values(now);
  if (!copy.known) return;
  // Only the window's cells, packed: the controller's buffer is the whole work area.
  const CellWindow& cells = now.cells;
  const auto width = static_cast<std::size_t>(cells.col_end - cells.col_begin);
  copy.values.resize(cells.cell_count());
  for (std::int32_t row = cells.row_begin; row < cells.row_end; ++row) {
    const double* from = now.at(cells.col_begin, row);
    std::copy(from, from + width, copy.values.begin() + static_cast<std::ptrdiff_t>((row - cells.row_begin) * width));
  }
  copy.adf = ctrl::EvaluatedAdf{now.grid, now.adf, cells, copy.values.data(), cells};
}

}  // namespace dfcov::sim
