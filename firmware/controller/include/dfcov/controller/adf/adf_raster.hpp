#pragma once
// An ADF evaluated over a block of map cells, a row at a time, with no exp per cell
// (docs/framework.md §2.5). Every hot loop of the controller, the estimate and the simulator's
// ground truth goes through this one evaluator, so they agree cell by cell:
//  - isotropic Gaussian: separable, A·gy[row]·gx[col], and the two tables themselves follow
//    geometric recurrences from their peaks (a handful of exps per raster, not one per cell,
//    row or column);
//  - rotated anisotropic Gaussian: along a row the exponent is quadratic in the column, so
//    the value follows an exact two-term multiplicative recurrence, started at the column
//    nearest the row's peak and walked outwards (the relative error grows by ~1 ulp a cell);
//  - field of view: the logistic arguments are linear in the cell offset, so e^(−u) is a
//    product of a column table and a row table, both geometric; one division per cell remains;
//  - polynomial: no transcendental at all.
// The cells visited are those of grid.window_of(adf.window) clipped to a region, exactly as
// every other pass decides membership.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/grid.hpp"
#include "dfcov/controller/adf/adf.hpp"

#ifndef DFCOV_MAX_WINDOW_SIDE_CELLS
#define DFCOV_MAX_WINDOW_SIDE_CELLS 128  // a ±4σ window of σ = 3 m is 49 cells at 0.5 m
#endif

namespace dfcov::ctrl {

inline constexpr std::int32_t kMaxWindowSideCells = DFCOV_MAX_WINDOW_SIDE_CELLS;

// Per-row gradient factors of the own ADF, used by coverage_term to form ∂ξ/∂p from moments.
// Field of view: f1 = 1 − s1, f2 = 1 − s2 (the logistic complements); polynomial: f1 = the
// factor ∂d/∂q = f1·(q − p) of (−4A(‖Δ‖² − ρ²)/ρ⁴); Gaussians use none.
struct RowFactors {
  double* f1 = nullptr;
  double* f2 = nullptr;
};

class AdfRaster {
 public:
  // `region` is a block of map cells (e.g. the agent's work area); only cells of the ADF's
  // own window inside it are evaluated. The window must be at most kMaxWindowSideCells wide:
  // fits() says whether it is.
  AdfRaster(const PreparedAdf& adf, const GridSpec& grid, const CellWindow& region);
  // The cells such a raster would cover (cells()), without building its tables.
  static CellWindow cells_of(const PreparedAdf& adf, const GridSpec& grid, const CellWindow& region);

  bool fits() const { return fits_; }
  bool empty() const { return cells_.empty(); }
  const CellWindow& cells() const { return cells_; }
  std::int32_t width() const { return cells_.col_end - cells_.col_begin; }
  const PreparedAdf& adf() const { return adf_; }
  // x of column col_begin + i minus the agent's x; y of `row` minus the agent's y. The window
  // may be at most kMaxWindowSideCells wide and tall.
  double dx(std::int32_t i) const { return dx_[static_cast<std::size_t>(i)]; }
  const double* dx_table() const { return dx_.data(); }
  double dy(std::int32_t row) const;

  // The values of row `row` (in cells()), for columns col_begin.. into out[0, width()).
  void values(std::int32_t row, double* out) const;
  // out[i] += gain·(value i of row `row`), the same values as values() gives.
  void add_row(std::int32_t row, double gain, double* out) const;
  // The same, with the gradient factors of the own ADF (see RowFactors).
  void values_and_factors(std::int32_t row, double* out, RowFactors factors) const;

 private:
  template <bool kFactors>
  void evaluate_row(std::int32_t row, double* out, RowFactors factors) const;
  void anisotropic_row(double dy, double* out) const;
  // kAdd: out[i] += gain·value, in the same pass (add_row), else out[i] = value.
  template <bool kFactors, bool kAdd>
  void fov_row(std::int32_t row, double* out, RowFactors factors, double gain) const;
  template <bool kFactors>
  void direct_row(double dy, double* out, RowFactors factors) const;

  PreparedAdf adf_{};
  GridSpec grid_{};
  CellWindow cells_{};
  bool fits_ = true;
  bool direct_ = false;  // the separable form would overflow: evaluate cell by cell
  // Quadratic form of the Gaussian exponent, −½(a·dx² + 2b·dx·dy + c·dy²).
  double quad_a_ = 0.0;
  double quad_b_ = 0.0;
  double quad_c_ = 0.0;
  // Field of view: u1 = α1·dx + β1·dy, u2 = α2·dx + β2·dy.
  double beta1_ = 0.0;
  double beta2_ = 0.0;
  // Tables of the cells() columns and rows: written for [0, width) and [0, height) before any
  // read, and deliberately not value-initialised (8 KB of zeroing per raster would cost more
  // than the raster).
  std::array<double, kMaxWindowSideCells> dx_;
  std::array<double, kMaxWindowSideCells> gx_;  // e^(−½a·dx²) (isotropic, field of view)
  std::array<double, kMaxWindowSideCells> x1_;  // e^(−α1·dx) (field of view)
  std::array<double, kMaxWindowSideCells> x2_;  // e^(−α2·dx)
  std::array<double, kMaxWindowSideCells> gy_;  // A·e^(−½c·dy²), per row of cells()
  std::array<double, kMaxWindowSideCells> y1_;  // e^(−β1·dy)
  std::array<double, kMaxWindowSideCells> y2_;  // e^(−β2·dy)
};

// A row-major block of values laid over the cells `block` of the map (a whole map, or an
// agent's work area). Not owning.
struct CellBuffer {
  double* data = nullptr;
  CellWindow block{};
  std::int32_t stride() const { return block.col_end - block.col_begin; }
  double* at(std::int32_t map_col, std::int32_t map_row) const {
    return data + static_cast<std::ptrdiff_t>(map_row - block.row_begin) * stride() + (map_col - block.col_begin);
  }
};

// Adds gain·d(q) to `buffer` over the raster's cells (which must lie inside buffer.block).
// Returns false, adding nothing, when the window is wider than kMaxWindowSideCells.
bool add_adf(const AdfRaster& raster, double gain, const CellBuffer& buffer);

}  // namespace dfcov::ctrl
