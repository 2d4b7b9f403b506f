#include "scenario/output_section.hpp"

#include "scenario/toml_fields.hpp"

namespace dfcov::sim::scenario_read {

OutputRead read_output(const TableView& output, std::optional<double> duration_s, Diagnostics& diag) {
  OutputRead out;
  check_keys(output, {"task_map_times_s"}, diag);
  const Field<std::vector<double>> times = get_numbers(output, "task_map_times_s", 0, Need::optional, diag);
  if (!times.present) {
    if (duration_s) {
      // Start, two intermediate moments and the end show how coverage builds up.
      const double d = *duration_s;
      out.task_map_times_s = {0.0, d / 3.0, 2.0 * d / 3.0, d};
    }
    return out;
  }
  if (!times.value) return out;
  const toml::array& array = *output.find("task_map_times_s").node->as_array();
  for (std::size_t i = 0; i < times.value->size(); ++i) {
    const double t = (*times.value)[i];
    if (duration_s && !(t >= 0.0 && t <= *duration_s)) {
      diag.error(place_of(*array.get(i)), index_path(times.origin.path, i) + ": must be within [0, " +
                                              format_number(*duration_s) + "] s (time.duration_s), got " +
                                              format_number(t));
    }
  }
  out.task_map_times_s = *times.value;
  return out;
}

}  // namespace dfcov::sim::scenario_read
