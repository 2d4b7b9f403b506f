#pragma once
// The coverage control term: ξ and ∂ξ/∂p_i computed over agent i's own window only
// (2.24)–(2.25), from a partial cTDF built from agent i and the neighbours whose windows
// overlap its own (2.26)–(2.27), docs/framework.md §4. With every overlapping neighbour
// present the result equals the centralised gradient.
//
// One pass over the window: the own ADF comes a row at a time from AdfRaster (no exp per
// cell), and ∂ξ/∂p_i is assembled from a few weighted moments of the cell offsets, because
// every ADF's pose gradient is a low-degree polynomial in (dx, dy) times values the row
// kernel already has.
#include <cstddef>

#include "dfcov/common/span.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/decide/work_area.hpp"
#include "dfcov/controller/task/cost.hpp"

namespace dfcov::ctrl {

class TaskField;

struct CoverageTerm {
  double xi_local = 0.0;         // ∫ over own window of f(e)σ
  Vec3 gradient = Vec3::Zero();  // ∂ξ/∂p_i
  std::size_t cells = 0;         // cells visited
  std::size_t neighbours_overlapping = 0;
};

// Over a prepared work area: also writes the own ADF into work.own_now() for the descent check.
CoverageTerm coverage_term(WorkArea& work, const CostParams& cost, const PreparedAdf& own);

// Prepares `work` from the given neighbours (held still, no reach) first. `weights` holds σ
// per map cell (empty: σ = 1).
CoverageTerm coverage_term(const TaskField& task, const CostParams& cost, Span<const float> weights,
                           const PlacedAdf& own, Span<const PlacedAdf> neighbours, WorkArea& work);

}  // namespace dfcov::ctrl
