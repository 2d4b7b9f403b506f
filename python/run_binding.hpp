#pragma once
// One in-process run from Python: the runner `dfsim run` uses (runner/in_process_runner.hpp),
// optionally the same output folder, and the log handed over as arrays (result_arrays.hpp).
#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "scenario/scenario.hpp"

namespace dfcov::python {

// What dfcov.run returns (docs/python.md, "Result").
struct RunResult {
  pybind11::dict metrics;
  pybind11::dict tracks;
  pybind11::list maps;
  pybind11::list estimates;
  pybind11::object connectivity;
  pybind11::dict summary;
  pybind11::list files;  // every file written into out_dir; empty without one
};

// Raises RuntimeError if a controller refuses its configuration (a bug: the loader checked),
// OSError if out_dir cannot be written.
RunResult run(const sim::Scenario& scenario, const std::optional<std::string>& out_dir);

}  // namespace dfcov::python
