#include "scenario/adf_table.hpp"

#include <iterator>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "dfcov/common/geometry.hpp"
#include "scenario/field_blame.hpp"
#include "scenario/range_rule.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

using ctrl::AdfKind;
using ctrl::AdfParams;

constexpr std::string_view kKindNames[] = {"gaussian", "field_of_view", "polynomial"};

std::vector<std::string_view> keys_of(AdfKind kind) {
  switch (kind) {
    case AdfKind::gaussian:
      return {"kind", "amplitude", "sigma_m", "sigma_x_m", "sigma_y_m", "window_sigmas"};
    case AdfKind::field_of_view:
      return {"kind", "amplitude", "sigma_m", "slope_per_m", "angle_deg", "angle_rad",
              "window_sigmas"};
    case AdfKind::polynomial:
      return {"kind", "amplitude", "radius_m"};
  }
  return {};
}

const std::vector<std::string_view> kAllKeys = {"kind",        "amplitude", "sigma_m",
                                                "sigma_x_m",   "sigma_y_m", "slope_per_m",
                                                "angle_deg",   "angle_rad", "radius_m",
                                                "window_sigmas"};

// Which kind a layer names, if any (a bad value is reported by the main read).
std::optional<std::size_t> layer_kind(const Layer& layer) {
  const toml::node* node = layer.table->get("kind");
  if (node == nullptr || !node->is_string()) return std::nullopt;
  const std::string& name = node->as_string()->get();
  for (std::size_t i = 0; i < std::size(kKindNames); ++i) {
    if (name == kKindNames[i]) return i;
  }
  return std::nullopt;
}

Need need_for(AdfUse use) { return use == AdfUse::complete ? Need::required : Need::optional; }

// Reads the Gaussian widths: sigma_m, or sigma_x_m with sigma_y_m, from one layer.
void read_gaussian_sigmas(const TableView& view, AdfUse use, Diagnostics& diag, AdfRead& out) {
  const std::size_t layer = view.first_layer_with_any({"sigma_m", "sigma_x_m", "sigma_y_m"});
  const TableView from = view.filtered([&](std::size_t i) { return i == layer; });
  const Field<double> iso = get_number(from, "sigma_m", Need::optional, diag);
  const Field<double> sx = get_number(from, "sigma_x_m", Need::optional, diag);
  const Field<double> sy = get_number(from, "sigma_y_m", Need::optional, diag);
  if (iso.present && (sx.present || sy.present)) {
    diag.error(iso.origin.place, iso.origin.path +
                                     ": give either sigma_m (isotropic) or sigma_x_m and "
                                     "sigma_y_m, not both");
    return;
  }
  if (iso.present) {
    store(iso, out.params.sigma_x_m, out.origins, "sigma_x_m");
    store(iso, out.params.sigma_y_m, out.origins, "sigma_y_m");
    return;
  }
  if (sx.present != sy.present) {
    report_missing(view, sx.present ? "sigma_y_m" : "sigma_x_m", diag,
                   "sigma_x_m and sigma_y_m go together");
  } else if (!sx.present && use == AdfUse::complete) {
    report_missing(view, "sigma_m", diag, "or sigma_x_m and sigma_y_m");
  }
  store(sx, out.params.sigma_x_m, out.origins, "sigma_x_m");
  store(sy, out.params.sigma_y_m, out.origins, "sigma_y_m");
}

// The field of view's full angle φ, in degrees or in radians, from one layer.
void read_fov_angle(const TableView& view, Diagnostics& diag, AdfRead& out) {
  const std::size_t layer = view.first_layer_with_any({"angle_deg", "angle_rad"});
  const TableView from = view.filtered([&](std::size_t i) { return i == layer; });
  const Field<double> deg = get_number(from, "angle_deg", Need::optional, diag);
  const Field<double> rad = get_number(from, "angle_rad", Need::optional, diag);
  if (deg.present && rad.present) {
    diag.error(rad.origin.place, rad.origin.path + ": give either angle_deg or angle_rad, not both");
    return;
  }
  if (rad.present) {
    store(rad, out.params.fov_angle_rad, out.origins, "fov_angle_rad");
    return;
  }
  if (deg.value) out.params.fov_angle_rad = *deg.value * kPi / 180.0;
  // Named angle_deg even when omitted: it is the key the user is most likely to add.
  Origin origin = deg.origin;
  origin.value_text = format_number(out.params.fov_angle_rad * 180.0 / kPi);
  out.origins["fov_angle_rad"] = origin;
}

// Each field is judged alone by the controller, in the default descriptor of the same kind;
// the rule is its row's range (kAdfRealFields), in degrees where the file gave the angle so.
void blame(const AdfRead& read, const TableView& view, Diagnostics& diag) {
  const Status status = ctrl::validate(read.params);
  if (is_ok(status)) return;
  const auto angle = read.origins.find("fov_angle_rad");
  const std::string_view suffix = "angle_rad";
  const bool in_radians = angle != read.origins.end() && angle->second.path.size() >= suffix.size() &&
                          angle->second.path.compare(angle->second.path.size() - suffix.size(),
                                                     suffix.size(), suffix) == 0;
  AdfParams baseline{};
  baseline.kind = read.params.kind;
  std::size_t blamed = 0;
  for (const ctrl::AdfRealField& row : ctrl::kAdfRealFields) {
    AdfParams alone = baseline;
    alone.*row.member = read.params.*row.member;
    const Status alone_status = ctrl::validate(alone);
    if (is_ok(alone_status)) continue;
    const auto origin = read.origins.find(row.key);
    if (origin == read.origins.end()) continue;
    const bool degrees = row.member == &AdfParams::fov_angle_rad && !in_radians;
    const std::string range = range_of(row, std::numeric_limits<double>::infinity(), degrees ? 180.0 / kPi : 1.0);
    report_field(origin->second, "must be " + range + (degrees ? " degrees" : ""), alone_status, diag);
    ++blamed;
  }
  if (blamed == 0) {
    diag.error(view.place(), view.path() + ": the controller rejects this descriptor (" + status_name(status) + ')');
  }
}

}  // namespace

AdfRead read_adf(const TableView& whole, AdfUse use, Diagnostics& diag) {
  AdfRead out;
  const std::size_t errors_before = diag.count();
  if (!whole.present()) return out;  // the caller reports a missing adf of its table

  const Field<std::size_t> kind = get_choice(whole, "kind", {"gaussian", "field_of_view", "polynomial"},
                                             need_for(use), diag);
  if (!kind.value) {
    check_keys(whole, kAllKeys, diag);
    return out;
  }
  out.params.kind = static_cast<AdfKind>(*kind.value);
  // A descriptor of another kind is a different sensor: keys of a lower layer (defaults.adf)
  // merge in only when it names the same kind or none.
  const TableView view = whole.filtered([&](std::size_t i) {
    const std::optional<std::size_t> k = layer_kind(whole.layers()[i]);
    return !k || *k == *kind.value;
  });
  const std::vector<std::string_view> known = keys_of(out.params.kind);
  check_keys(view, known, diag, kAllKeys,
             "not a key of kind = \"" + std::string(kKindNames[*kind.value]) + '"');

  store(get_number(view, "amplitude", need_for(use), diag), out.params.amplitude, out.origins,
        "amplitude");
  switch (out.params.kind) {
    case AdfKind::gaussian:
      read_gaussian_sigmas(view, use, diag, out);
      break;
    case AdfKind::field_of_view: {
      const Field<double> sigma = get_number(view, "sigma_m", need_for(use), diag);
      store(sigma, out.params.sigma_x_m, out.origins, "sigma_x_m");
      store(sigma, out.params.sigma_y_m, out.origins, "sigma_y_m");
      store(get_number(view, "slope_per_m", Need::optional, diag), out.params.fov_slope_per_m,
            out.origins, "fov_slope_per_m");
      read_fov_angle(view, diag, out);
      break;
    }
    case AdfKind::polynomial:
      store(get_number(view, "radius_m", need_for(use), diag), out.params.radius_m, out.origins,
            "radius_m");
      break;
  }
  if (out.params.kind != AdfKind::polynomial) {
    store(get_number(view, "window_sigmas", Need::optional, diag), out.params.window_sigmas,
          out.origins, "window_sigmas");
  }
  if (use == AdfUse::complete) blame(out, view, diag);
  out.ok = diag.count() == errors_before;
  return out;
}

}  // namespace dfcov::sim::scenario_read
