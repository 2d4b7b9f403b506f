#include "run_binding.hpp"

#include "report/run_outputs.hpp"
#include "result_arrays.hpp"
#include "runner/in_process_runner.hpp"
#include "summary_dict.hpp"

namespace py = pybind11;

namespace dfcov::python {

RunResult run(const sim::Scenario& scenario, const std::optional<std::string>& out_dir) {
  sim::InProcessResult ran;
  sim::WrittenOutputs written;
  {
    // A run takes seconds to minutes and touches no Python object: other threads may go on.
    py::gil_scoped_release unlocked;
    ran = sim::run_in_process(scenario);
    if (ran.error.empty() && out_dir) written = sim::write_run_outputs(scenario, ran.log, *out_dir);
  }
  if (!ran.error.empty()) throw std::runtime_error(ran.error);
  if (!written.error.empty()) {
    PyErr_SetString(PyExc_OSError, written.error.c_str());
    throw py::error_already_set();
  }
  RunResult result;
  result.metrics = metrics_arrays(ran.log);
  result.tracks = track_arrays(ran.log);
  result.maps = map_arrays(scenario, ran.log);
  result.estimates = estimate_arrays(scenario, ran.log);
  result.connectivity = connectivity_arrays(ran.log);
  result.summary = summary_dict(scenario, ran.log);
  for (const std::string& file : written.files) result.files.append(file);
  return result;
}

}  // namespace dfcov::python
