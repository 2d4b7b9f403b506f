#include "dfcov/controller/estimate/coverage_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "dfcov/controller/adf/adf_raster.hpp"

namespace dfcov::ctrl {

Status CoverageEstimate::configure(const GridSpec& grid, double decay_rate_per_s,
                                   double required_coverage) {
  configured_ = false;
  const Status s = grid.validate(kMaxMapCells);
  if (!is_ok(s)) return s;
  if (!std::isfinite(decay_rate_per_s) || !std::isfinite(required_coverage)) return Status::not_finite;
  if (decay_rate_per_s > 0.0 || required_coverage <= 0.0) return Status::invalid_argument;
  grid_ = grid;
  decay_rate_per_s_ = decay_rate_per_s;
  tile_step_ = tile_step_for(required_coverage);
  configured_ = true;
  clear();
  return Status::ok;
}

void CoverageEstimate::clear() {
  const std::size_t n = grid_.cell_count();
  for (std::size_t i = 0; i < n; ++i) {
    direct_[i] = 0.0;
    merged_[i] = 0.0;
  }
  sources_.clear();
  time_s_ = 0.0;
  scale_ = 1.0;
}

namespace {
// Below this the stored values (Î/scale) would approach overflow within a few more decades.
constexpr double kSmallestScale = 1e-150;
}  // namespace

void CoverageEstimate::renormalise() {
  const std::size_t n = grid_.cell_count();
  for (std::size_t i = 0; i < n; ++i) {
    direct_[i] *= scale_;
    merged_[i] *= scale_;
  }
  scale_ = 1.0;
}

void CoverageEstimate::values_row(std::size_t first, std::int32_t count, double* out) const {
  const double* d = direct_.data() + first;
  const double* m = merged_.data() + first;
  const double scale = scale_;
  for (std::int32_t i = 0; i < count; ++i) out[i] = (d[i] > m[i] ? d[i] : m[i]) * scale;
}

void CoverageEstimate::missing_row(std::size_t first, std::int32_t count, double required, double* out) const {
  const double* d = direct_.data() + first;
  const double* m = merged_.data() + first;
  const double scale = scale_;
  for (std::int32_t i = 0; i < count; ++i) {
    const double missing = required - (d[i] > m[i] ? d[i] : m[i]) * scale;
    out[i] = missing > 0.0 ? missing : 0.0;
  }
}

Status CoverageEstimate::advance_to(double time_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(time_s)) return Status::not_finite;
  if (time_s < time_s_) return Status::invalid_argument;
  if (decay_rate_per_s_ < 0.0 && time_s > time_s_) {
    scale_ *= std::exp(decay_rate_per_s_ * (time_s - time_s_));
    if (scale_ < kSmallestScale) renormalise();
  }
  time_s_ = time_s;
  return Status::ok;
}

double CoverageEstimate::credit(double duration_s, double age_s) const {
  if (decay_rate_per_s_ == 0.0) return duration_s;
  return (1.0 - std::exp(decay_rate_per_s_ * duration_s)) / -decay_rate_per_s_ *
         std::exp(decay_rate_per_s_ * age_s);
}

void CoverageEstimate::add_adf(const PlacedAdf& placed, double gain) {
  const PreparedAdf adf = prepare_adf(placed.params, placed.pose);
  const double stored_gain = gain / scale_;
  if (ctrl::add_adf(AdfRaster(adf, grid_, grid_.whole()), stored_gain, CellBuffer{direct_.data(), grid_.whole()})) return;
  const CellWindow w = grid_.window_of(adf.window);  // wider than the row kernel: cell by cell
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row) {
    for (std::int32_t col = w.col_begin; col < w.col_end; ++col) {
      direct_[grid_.index(col, row)] += stored_gain * adf_value(adf, grid_.cell_centre(col, row));
    }
  }
}

namespace {
// out[i] += gain·in[i], as AdfRaster::add_row adds a row of values. Not inlined: GCC 12
// vectorises this loop alone (with a check that the two rows do not overlap), but not once it
// is inlined into add_evaluated, where it then costs twice the instructions.
[[gnu::noinline]] void add_scaled(const double* in, double gain, std::int32_t n, double* out) {
  for (std::int32_t i = 0; i < n; ++i) out[i] += gain * in[i];
}
}  // namespace

bool CoverageEstimate::add_evaluated(const EvaluatedAdf& held, const PlacedAdf& adf, double gain) {
  const Pose& a = held.adf.pose;
  const Pose& b = adf.pose;
  if (!same_adf_params(held.adf.params, adf.params) || a.x_m != b.x_m || a.y_m != b.y_m || a.theta_rad != b.theta_rad) {
    return false;
  }
  if (!held.grid.same_grid(grid_)) return false;
  const CellWindow& w = held.cells;
  // A clipped raster walks its tables from other columns: other bits.
  if (w.empty() || !w.same_cells(grid_.window_of(adf_window(adf.params, adf.pose)))) return false;
  if (held.values == nullptr || !held.block.contains(w)) return false;
  const double stored_gain = gain / scale_;
  const std::int32_t n = w.col_end - w.col_begin;
  const double* in = held.at(w.col_begin, w.row_begin);
  const std::ptrdiff_t in_stride = held.block.col_end - held.block.col_begin;
  double* out = direct_.data() + grid_.index(w.col_begin, w.row_begin);
  const auto out_stride = static_cast<std::ptrdiff_t>(grid_.cols);
  for (std::int32_t row = w.row_begin; row < w.row_end; ++row, in += in_stride, out += out_stride) {
    add_scaled(in, stored_gain, n, out);
  }
  return true;
}

SampleOutcome CoverageEstimate::add_sample(const CoverageSample& sample, const EvaluatedAdf* held) {
  if (!configured_ || !std::isfinite(sample.time_s) || !std::isfinite(sample.hold_s) ||
      !(sample.hold_s > 0.0) || !is_finite(sample.adf.pose) || !is_ok(validate(sample.adf.params)) ||
      sample.time_s > time_s_) {
    return SampleOutcome::rejected;
  }
  SourceTrack* track = nullptr;
  for (SourceTrack& t : sources_) {
    if (t.id == sample.source_id) track = &t;
  }
  if (track == nullptr) {
    if (!is_ok(sources_.push_back(SourceTrack{sample.source_id, sample.time_s, sample.hold_s, sample.adf}))) {
      return SampleOutcome::rejected;
    }
    return SampleOutcome::first;
  }
  if (sample.time_s <= track->time_s) return SampleOutcome::stale;
  // The previous pose is known to have been held for at most its hold time.
  const double held_s = std::fmin(sample.time_s - track->time_s, track->hold_s);
  const double age_s = time_s_ - (track->time_s + held_s);
  const double gain = credit(held_s, age_s);
  if (held == nullptr || !add_evaluated(*held, track->adf, gain)) add_adf(track->adf, gain);
  *track = SourceTrack{sample.source_id, sample.time_s, sample.hold_s, sample.adf};
  return SampleOutcome::integrated;
}

Status CoverageEstimate::merge_tile(const CoverageTile& tile) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(tile.time_s) || !std::isfinite(tile.coverage_per_count)) return Status::not_finite;
  if (!(tile.coverage_per_count > 0.0) || tile.time_s > time_s_) return Status::invalid_argument;
  if (tile.tile_col < 0 || tile.tile_row < 0 || tile.tile_col >= tile_cols() || tile.tile_row >= tile_rows()) {
    return Status::out_of_range;
  }
  // A tile from the past is decayed to the present: what it says can only have faded since.
  const double age_factor = decay_rate_per_s_ < 0.0 ? std::exp(decay_rate_per_s_ * (time_s_ - tile.time_s)) : 1.0;
  const std::int32_t first_col = tile.tile_col * kTileSideCells;
  const std::int32_t cols = std::min(kTileSideCells, grid_.cols - first_col);
  const std::int32_t rows = std::min(kTileSideCells, grid_.rows - tile.tile_row * kTileSideCells);
  // Without decay (effective coverage, or a persistent tile that is not old and a scale still
  // at 1) both factors are 1 and drop out exactly, and the row is a plain maximum.
  const bool unit = age_factor == 1.0 && scale_ == 1.0;
  for (std::int32_t r = 0; r < rows; ++r) {
    const std::uint16_t* counts = tile.counts.data() + r * kTileSideCells;
    double* merged = merged_.data() + grid_.index(first_col, tile.tile_row * kTileSideCells + r);
    if (unit) {
      for (std::int32_t c = 0; c < cols; ++c) {
        const double value = counts[c] * tile.coverage_per_count;
        merged[c] = value > merged[c] ? value : merged[c];
      }
    } else {
      for (std::int32_t c = 0; c < cols; ++c) {
        const double value = counts[c] * tile.coverage_per_count * age_factor / scale_;
        merged[c] = value > merged[c] ? value : merged[c];
      }
    }
  }
  return Status::ok;
}

Status CoverageEstimate::make_tile(std::uint16_t source_id, std::int32_t tile_col, std::int32_t tile_row,
                                   CoverageTile& tile) const {
  if (!configured_) return Status::not_configured;
  if (tile_col < 0 || tile_row < 0 || tile_col >= tile_cols() || tile_row >= tile_rows()) {
    return Status::out_of_range;
  }
  tile.source_id = source_id;
  tile.time_s = time_s_;
  tile.tile_col = tile_col;
  tile.tile_row = tile_row;
  tile.coverage_per_count = tile_step_;
  tile.counts.fill(0);  // cells past the map's edge
  const std::int32_t first_col = tile_col * kTileSideCells;
  const std::int32_t cols = std::min(kTileSideCells, grid_.cols - first_col);
  const std::int32_t rows = std::min(kTileSideCells, grid_.rows - tile_row * kTileSideCells);
  double values[kTileSideCells];
  const double inverse_step = 1.0 / tile_step_;
  for (std::int32_t r = 0; r < rows; ++r) {
    values_row(grid_.index(first_col, tile_row * kTileSideCells + r), cols, values);
    std::uint16_t* counts = tile.counts.data() + r * kTileSideCells;
    for (std::int32_t c = 0; c < cols; ++c) counts[c] = quantise_down(values[c], tile_step_, inverse_step);
  }
  return Status::ok;
}

}  // namespace dfcov::ctrl
