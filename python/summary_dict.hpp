#pragma once
// summary.json as a Python dict. The JSON is built by the one function dfsim uses
// (report/run_outputs.hpp, write_summary_json), so the dict can never disagree with the file.
#include <pybind11/pybind11.h>

#include "runner/run_log.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::python {

pybind11::dict summary_dict(const sim::Scenario& scenario, const sim::RunLog& log);

}  // namespace dfcov::python
