// The Python module `dfcov` (docs/python.md): load a scenario, run it in-process, get the
// run's numbers as NumPy arrays. This file only declares what Python sees; the loading, the
// run and the conversions live in their own files.
#include <pybind11/pybind11.h>

#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "dfcov/version.hpp"
#include "run_binding.hpp"
#include "scenario_loading.hpp"

namespace py = pybind11;
using dfcov::sim::Scenario;

namespace {

// dfcov.ScenarioError, created once per interpreter and never freed: the translator below may
// run until the interpreter's very end, after the module's globals are gone.
PyObject* scenario_error_type = nullptr;

void translate_scenario_errors(std::exception_ptr thrown) {
  try {
    if (thrown) std::rethrow_exception(thrown);
  } catch (const dfcov::python::ScenarioLoadFailed& failure) {
    py::list errors;
    for (const dfcov::sim::ScenarioError& e : failure.errors()) {
      errors.append(py::make_tuple(e.file, e.line, e.column, e.message));
    }
    const py::object error = py::reinterpret_borrow<py::object>(scenario_error_type)(failure.what());
    error.attr("errors") = errors;
    PyErr_SetObject(scenario_error_type, error.ptr());
  }
}

// Paths may be str or pathlib.Path, as anywhere else in Python.
std::string path_text(const py::object& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

std::optional<std::string> optional_path(const py::object& path) {
  if (path.is_none()) return std::nullopt;
  return path_text(path);
}

std::string scenario_repr(const Scenario& s) {
  char duration[32];
  std::snprintf(duration, sizeof duration, "%g", s.duration_s);
  return "<dfcov.Scenario '" + s.name + "': " + std::to_string(s.agents.size()) + " agents, " +
         std::to_string(s.grid.rows) + " x " + std::to_string(s.grid.cols) + " cells, " + duration + " s>";
}

void declare_scenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "A loaded, checked scenario (docs/scenario-format.md). Made by load() and load_text().")
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("source_path", &Scenario::source_path, "the file it was read from (or the name given to load_text)")
      .def_readonly("source_text", &Scenario::source_text, "the TOML that runs, overrides included (scenario.toml of a run)")
      .def_property_readonly("overrides",
                             [](const Scenario& s) {
                               py::list out;
                               for (const auto& o : s.overrides) out.append(o.key + '=' + o.value);
                               return out;
                             })
      .def_property_readonly("agent_ids",
                             [](const Scenario& s) {
                               py::list out;
                               for (const auto& a : s.agents) out.append(a.config.id);
                               return out;
                             })
      .def_property_readonly("grid_rows", [](const Scenario& s) { return s.grid.rows; })
      .def_property_readonly("grid_cols", [](const Scenario& s) { return s.grid.cols; })
      .def_property_readonly("cell_m", [](const Scenario& s) { return s.grid.cell_m; })
      .def_readonly("duration_s", &Scenario::duration_s)
      .def_readonly("period_s", &Scenario::period_s)
      .def(
          "run", [](const Scenario& s, const py::object& out_dir) { return dfcov::python::run(s, optional_path(out_dir)); },
          py::arg("out_dir") = py::none(), "the same as dfcov.run(self, out_dir)")
      .def("__repr__", &scenario_repr);
}

void declare_result(py::module_& m) {
  using dfcov::python::RunResult;
  py::class_<RunResult>(m, "Result", "The numbers of one in-process run (docs/python.md, \"Result\").")
      .def_readonly("metrics", &RunResult::metrics, "{column of metrics.csv: float64 array per logged step}")
      .def_readonly("tracks", &RunResult::tracks, "{agent id: {column of agents.csv: array per logged step}}")
      .def_readonly("maps", &RunResult::maps, "[(t_s, desired d* (rows, cols), coverage d (rows, cols))]")
      .def_readonly("estimates", &RunResult::estimates,
                    "[(t_s, {agent id: estimate (rows, cols)})] at the map times (in-process coverage tasks)")
      .def_readonly("connectivity", &RunResult::connectivity, "columns of connectivity.csv, or None without a graph")
      .def_readonly("summary", &RunResult::summary, "summary.json as a dict")
      .def_readonly("files", &RunResult::files, "the files written into out_dir")
      .def("__repr__", [](const RunResult& r) {
        return "<dfcov.Result: " + std::to_string(py::len(r.metrics["t"])) + " logged steps, " +
               std::to_string(py::len(r.tracks)) + " agents, " + std::to_string(py::len(r.maps)) + " maps>";
      });
}

}  // namespace

PYBIND11_MODULE(dfcov, m) {
  m.doc() = "dfcov: load coverage-control scenarios, run them in-process, read the results as NumPy arrays";
  m.attr("__version__") = dfcov::kVersion;
  m.attr("version_line") = dfcov::kVersionLine;

  // A ValueError, so `except ValueError` code written for bad input keeps working.
  scenario_error_type = PyErr_NewExceptionWithDoc(
      "dfcov.ScenarioError",
      "The loader refused a scenario or an override. str(e) is every problem as file:line:column: message; "
      "e.errors lists them as (file, line, column, message), line and column 0 when unknown.",
      PyExc_ValueError, nullptr);
  if (scenario_error_type == nullptr) throw py::error_already_set();
  m.attr("ScenarioError") = py::handle(scenario_error_type);
  py::register_exception_translator(&translate_scenario_errors);

  declare_scenario(m);
  declare_result(m);

  m.def(
      "load",
      [](const py::object& path, const py::object& overrides) {
        return dfcov::python::load_file(path_text(path), overrides);
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Reads and checks a scenario file, with overrides ({KEY: value} or ['KEY=VALUE', ...]) applied as dfsim's --set.");
  m.def(
      "load_text",
      [](const std::string& text, const std::string& name, const py::object& overrides) {
        return dfcov::python::load_text(text, name, overrides);
      },
      py::arg("text"), py::arg("name") = "<text>", py::arg("overrides") = py::none(),
      "The same from TOML text; `name` stands for the file in errors, and relative paths start at its folder.");
  m.def(
      "run", [](const Scenario& s, const py::object& out_dir) { return dfcov::python::run(s, optional_path(out_dir)); },
      py::arg("scenario"), py::arg("out_dir") = py::none(),
      "Runs the scenario in-process, as `dfsim run`; with out_dir, writes the same outputs there too.");
}
