#include "scenario/task_section.hpp"

#include <cmath>

#include "dfcov/controller/capacity.hpp"
#include "scenario/adf_table.hpp"
#include "scenario/field_blame.hpp"
#include "scenario/raster_csv.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

namespace {

using ctrl::TaskKind;
using ctrl::TaskSpec;

const std::vector<std::string_view> kAllTaskKeys = {
    "kind", "level", "density", "sinusoid", "raster", "targets", "required_coverage", "decay_rate_per_s"};

std::string unused_note(std::string_view kind) {
  return "not used when kind = \"" + std::string(kind) + '"';
}

void read_uniform(const TableView& task, Diagnostics& diag, TaskSpec& spec) {
  check_keys(task, {"kind", "level"}, diag, kAllTaskKeys, unused_note("uniform"));
  FieldOrigins origins;
  store(get_number(task, "level", Need::optional, diag), spec.uniform_level, origins, "level");
  using P = Probe<TaskSpec>;
  const std::vector<P> probes = {
      {"level", [](const TaskSpec& f, TaskSpec& t) { t.uniform_level = f.uniform_level; }, "must be > 0"}};
  TaskSpec baseline;
  baseline.kind = TaskKind::uniform;
  blame_fields(spec, baseline, [](const TaskSpec& t) { return ctrl::validate(t); }, probes, origins, diag);
}

void read_sinusoid(const TableView& task, Diagnostics& diag, TaskSpec& spec) {
  check_keys(task, {"kind", "density", "sinusoid"}, diag, kAllTaskKeys,
             "not used when kind = \"static\" and density = \"sinusoid\"");
  const TableView sinusoid = task.sub("sinusoid", diag);
  check_keys(sinusoid, {"amplitude", "wavenumber_per_m", "offset"}, diag);
  const std::size_t errors_before = diag.count();
  FieldOrigins origins;
  store(get_number(sinusoid, "amplitude", Need::optional, diag), spec.sinusoid.amplitude, origins, "a");
  store(get_number(sinusoid, "wavenumber_per_m", Need::optional, diag), spec.sinusoid.wavenumber_per_m,
        origins, "k");
  store(get_number(sinusoid, "offset", Need::optional, diag), spec.sinusoid.offset, origins, "c");
  if (diag.count() != errors_before) return;
  // Once every number is finite the controller has one rule left, on the pair: d* ≥ 0.
  const Status status = ctrl::validate(spec);
  if (!is_ok(status)) {
    diag.error(sinusoid.place(),
               sinusoid.path() + ": the density offset + amplitude·(sin(k(x + y)) + cos(k(x − y))) "
               "must be ≥ 0 everywhere, so offset must be ≥ 2·|amplitude|; got offset " +
                   origins["c"].value_text + " and amplitude " + origins["a"].value_text);
  }
}

void read_raster(const TableView& task, const std::optional<GridSpec>& grid,
                 const std::filesystem::path& base_dir, Diagnostics& diag, TaskRead& out) {
  check_keys(task, {"kind", "density", "raster"}, diag, kAllTaskKeys,
             "not used when kind = \"static\" and density = \"raster\"");
  const Field<std::string> raster = get_string(task, "raster", Need::required, diag);
  if (!raster.value) return;
  if (raster.value->empty()) {
    diag.error(raster.origin.place, raster.origin.path + ": must name a CSV file");
    return;
  }
  if (!grid) return;  // its size is unknown: [world] has already been reported
  const std::filesystem::path csv = (base_dir / *raster.value).lexically_normal();
  if (auto values = read_raster_csv(csv.string(), grid->cols, grid->rows, raster.origin.path,
                                    raster.origin.place, diag)) {
    out.raster = std::move(*values);
  }
}

// effective and persistent coverage: C*, and δ for persistent coverage only.
void read_coverage(const TableView& task, Diagnostics& diag, TaskSpec& spec) {
  const bool persistent = spec.kind == TaskKind::persistent;
  if (persistent) {
    check_keys(task, {"kind", "required_coverage", "decay_rate_per_s"}, diag, kAllTaskKeys,
               unused_note("persistent"));
  } else {
    check_keys(task, {"kind", "required_coverage"}, diag, kAllTaskKeys, unused_note("effective"));
  }
  FieldOrigins origins;
  store(get_number(task, "required_coverage", Need::optional, diag), spec.required_coverage, origins,
        "required_coverage");
  TaskSpec baseline;
  baseline.kind = spec.kind;
  using P = Probe<TaskSpec>;
  std::vector<P> probes = {{"required_coverage",
                            [](const TaskSpec& f, TaskSpec& t) { t.required_coverage = f.required_coverage; },
                            "must be > 0"}};
  if (persistent) {
    // Required, so there is no default to blame: a missing or mistyped δ is already reported.
    const Field<double> decay = get_number(task, "decay_rate_per_s", Need::required, diag);
    if (decay.value) store(decay, spec.decay_rate_per_s, origins, "decay_rate_per_s");
    baseline.decay_rate_per_s = -1.0;
    probes.push_back({"decay_rate_per_s",
                      [](const TaskSpec& f, TaskSpec& t) { t.decay_rate_per_s = f.decay_rate_per_s; },
                      "must be < 0 (coverage decays)"});
  }
  blame_fields(spec, baseline, [](const TaskSpec& t) { return ctrl::validate(t); }, probes, origins, diag);
}

void read_targets(const TableView& task, Diagnostics& diag, TaskSpec& spec) {
  check_keys(task, {"kind", "targets"}, diag, kAllTaskKeys, unused_note("targets"));
  const TableView::Found found = task.find("targets");
  if (found.node == nullptr) {
    report_missing(task, "targets", diag, "kind = \"targets\" needs at least one [[task.targets]]");
    return;
  }
  const toml::array* targets = found.node->as_array();
  if (targets == nullptr) {
    diag.error(place_of(*found.node), found.path + ": expected an array of tables ([[task.targets]]), got " +
                                          type_phrase(found.node->type()));
    return;
  }
  if (targets->empty()) {
    diag.error(place_of(*found.node), found.path + ": at least one target is needed");
    return;
  }
  for (std::size_t i = 0; i < targets->size(); ++i) {
    const toml::node& node = *targets->get(i);
    const std::string path = index_path(found.path, i);
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      diag.error(place_of(node), path + ": expected a table, got " + type_phrase(node.type()));
      continue;
    }
    const TableView target(*table, path);
    check_keys(target, {"position_m", "adf"}, diag);
    const auto position = get_numbers(target, "position_m", 2, Need::required, diag);
    const TableView adf_view = target.sub("adf", diag);
    if (!adf_view.present() && !target.find("adf").node) report_missing(target, "adf", diag);
    const AdfRead adf = read_adf(adf_view, AdfUse::complete, diag);
    ctrl::Target t;
    if (position.value) {
      t.x_m = (*position.value)[0];
      t.y_m = (*position.value)[1];
    }
    t.descriptor = adf.params;
    if (!is_ok(spec.targets.push_back(t))) {
      diag.error(target.place(), path + ": at most " + std::to_string(ctrl::kMaxTargets) +
                                     " targets fit the controller (ctrl::kMaxTargets)");
      return;
    }
  }
}

}  // namespace

std::optional<TaskRead> read_task(const TableView& task, const std::optional<GridSpec>& grid,
                                  const std::filesystem::path& base_dir, Diagnostics& diag) {
  const std::size_t errors_before = diag.count();
  TaskRead out;
  const Field<std::size_t> kind =
      get_choice(task, "kind", {"uniform", "static", "targets", "effective", "persistent"},
                 Need::required, diag);
  if (!kind.value) {
    check_keys(task, kAllTaskKeys, diag);
    return std::nullopt;
  }
  out.spec.kind = static_cast<TaskKind>(*kind.value);  // the names are in TaskKind order
  switch (out.spec.kind) {
    case TaskKind::uniform:
      read_uniform(task, diag, out.spec);
      break;
    case TaskKind::static_density: {
      const Field<std::size_t> density =
          get_choice(task, "density", {"sinusoid", "raster"}, Need::required, diag);
      if (!density.value) {
        check_keys(task, kAllTaskKeys, diag);
        return std::nullopt;
      }
      out.spec.density_source = static_cast<ctrl::DensitySource>(*density.value);
      if (out.spec.density_source == ctrl::DensitySource::sinusoid) {
        read_sinusoid(task, diag, out.spec);
      } else {
        read_raster(task, grid, base_dir, diag, out);
      }
      break;
    }
    case TaskKind::target_assignment:
      read_targets(task, diag, out.spec);
      break;
    case TaskKind::effective:
    case TaskKind::persistent:
      read_coverage(task, diag, out.spec);
      break;
  }
  if (diag.count() != errors_before) return std::nullopt;
  // Every field has passed its own check; whatever the controller still rejects is reported
  // whole rather than left silent.
  const Status status = ctrl::validate(out.spec);
  if (!is_ok(status)) {
    diag.error(task.place(), std::string("task: the controller rejects this task (") +
                                 status_name(status) + ')');
    return std::nullopt;
  }
  return out;
}

}  // namespace dfcov::sim::scenario_read
