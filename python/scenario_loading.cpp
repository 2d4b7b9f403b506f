#include "scenario_loading.hpp"

#include <utility>

namespace py = pybind11;

namespace dfcov::python {

namespace {

// Every problem on its own line, as `dfsim check` prints them.
std::string joined(const std::vector<sim::ScenarioError>& errors) {
  std::string text;
  for (const sim::ScenarioError& e : errors) {
    if (!text.empty()) text += '\n';
    text += e.to_string();
  }
  return text.empty() ? std::string("the scenario was refused") : text;
}

// A Python value as the TOML text `--set` would be given for it.
std::string toml_text(const py::handle& value) {
  // bool before int: True is an int in Python, but `true` in TOML.
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  // Through the numbers ABCs, so NumPy scalars (numpy.int64, numpy.float64) count as numbers.
  const py::module_ numbers = py::module_::import("numbers");
  const auto as_object = py::reinterpret_borrow<py::object>(value);
  if (py::isinstance(value, numbers.attr("Integral"))) return py::str(py::int_(as_object)).cast<std::string>();
  // repr() is the shortest text that reads back as the same double, and it spells inf and nan
  // the way TOML does.
  if (py::isinstance(value, numbers.attr("Real"))) return py::repr(py::float_(as_object)).cast<std::string>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string text = "[";
    for (const py::handle item : value) {
      if (text.size() > 1) text += ", ";
      // Inside an array a string must be quoted; json.dumps quotes as TOML's basic strings do.
      text += py::isinstance<py::str>(item) ? py::module_::import("json").attr("dumps")(item).cast<std::string>()
                                            : toml_text(item);
    }
    return text + "]";
  }
  throw py::type_error("override value " + py::repr(value).cast<std::string>() +
                       ": expected bool, int, float, str or a list of them");
}

// The same parse `dfsim run --set` does, with its message on failure.
sim::ScenarioOverride parsed(const std::string& text) {
  std::string error;
  if (const auto o = sim::parse_override(text, error)) return *o;
  sim::ScenarioError e;
  e.file = "--set";
  e.message = error;
  throw ScenarioLoadFailed({e});
}

sim::Scenario loaded_or_thrown(sim::ScenarioLoad load) {
  if (!load.scenario) throw ScenarioLoadFailed(std::move(load.errors));
  return std::move(*load.scenario);
}

}  // namespace

ScenarioLoadFailed::ScenarioLoadFailed(std::vector<sim::ScenarioError> errors)
    : std::runtime_error(joined(errors)), errors_(std::move(errors)) {}

std::vector<sim::ScenarioOverride> overrides_from_python(const py::handle& overrides) {
  std::vector<sim::ScenarioOverride> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, value] : overrides.cast<py::dict>()) {
      out.push_back(parsed(py::str(key).cast<std::string>() + '=' + toml_text(value)));
    }
    return out;
  }
  // A lone string would otherwise be taken as an iterable of one-character texts.
  if (py::isinstance<py::str>(overrides)) return {parsed(overrides.cast<std::string>())};
  for (const py::handle text : overrides) {
    if (!py::isinstance<py::str>(text)) {
      throw py::type_error("overrides: expected 'KEY=VALUE' texts, got " + py::repr(text).cast<std::string>());
    }
    out.push_back(parsed(text.cast<std::string>()));
  }
  return out;
}

sim::Scenario load_file(const std::string& path, const py::handle& overrides) {
  const std::vector<sim::ScenarioOverride> changes = overrides_from_python(overrides);
  sim::ScenarioLoad load;
  {
    py::gil_scoped_release unlocked;  // reading and checking touch no Python object
    load = sim::load_scenario_file(path, changes);
  }
  return loaded_or_thrown(std::move(load));
}

sim::Scenario load_text(const std::string& text, const std::string& source_name, const py::handle& overrides) {
  const std::vector<sim::ScenarioOverride> changes = overrides_from_python(overrides);
  sim::ScenarioLoad load;
  {
    py::gil_scoped_release unlocked;
    load = sim::load_scenario_text(text, source_name, changes);
  }
  return loaded_or_thrown(std::move(load));
}

}  // namespace dfcov::python
