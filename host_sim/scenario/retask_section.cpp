#include "scenario/retask_section.hpp"

#include <algorithm>

#include "scenario/number_text.hpp"
#include "scenario/task_section.hpp"
#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

std::vector<RetaskSpec> read_retasks(const TableView& root, const std::optional<GridSpec>& grid,
                                     const std::filesystem::path& base_dir, std::optional<double> duration_s,
                                     Diagnostics& diag) {
  std::vector<RetaskSpec> out;
  const TableView::Found found = root.find("retask");
  if (found.node == nullptr) return out;
  const toml::array* retasks = found.node->as_array();
  if (retasks == nullptr) {
    diag.error(place_of(*found.node), "retask: expected an array of tables ([[retask]]), got " +
                                          std::string(type_phrase(found.node->type())));
    return out;
  }
  for (std::size_t i = 0; i < retasks->size(); ++i) {
    const toml::node& node = *retasks->get(i);
    const std::string path = index_path("retask", i);
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      diag.error(place_of(node), path + ": expected a table, got " + type_phrase(node.type()));
      continue;
    }
    const TableView retask(*table, path);
    check_keys(retask, {"at_s", "task"}, diag);
    RetaskSpec spec;
    const Field<double> at = get_number(retask, "at_s", Need::required, diag);
    if (at.value) {
      spec.at_s = *at.value;
      if (duration_s && !(*at.value >= 0.0 && *at.value <= *duration_s)) {
        diag.error(at.origin.place, at.origin.path + ": must be within [0, " + format_number(*duration_s) +
                                        "] s (time.duration_s), got " + format_number(*at.value));
      }
    }
    const TableView task_view = retask.sub("task", diag);
    if (!task_view.present()) {
      diag.error(place_of(node), path + ".task: missing (a table with the keys of [task])");
      continue;
    }
    const std::optional<TaskRead> task = read_task(task_view, grid, base_dir, diag);
    if (!task) continue;
    spec.task = task->spec;
    spec.raster = task->raster;
    out.push_back(std::move(spec));
  }
  std::stable_sort(out.begin(), out.end(), [](const RetaskSpec& a, const RetaskSpec& b) { return a.at_s < b.at_s; });
  return out;
}

}  // namespace dfcov::sim::scenario_read
