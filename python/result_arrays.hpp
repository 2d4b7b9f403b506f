#pragma once
// A run's log (runner/run_log.hpp) as NumPy arrays: the numbers metrics.csv, agents.csv,
// connectivity.csv and the task_map_/ctdf_ .npy files hold, without the text round trip.
// Every array is a fresh float64 copy owned by Python, so it outlives the log.
#include <pybind11/pybind11.h>

#include "runner/run_log.hpp"
#include "scenario/scenario.hpp"

namespace dfcov::python {

// {column: 1-D array}, the columns of metrics.csv in its order, one element per logged step.
pybind11::dict metrics_arrays(const sim::RunLog& log);

// {agent id: {column: 1-D array}}, the columns of agents.csv but `id`; `mode` is an array of str.
// estimate_error (energy) is NaN where agents.csv leaves it empty.
pybind11::dict track_arrays(const sim::RunLog& log);

// [(t_s, desired d* (rows, cols), coverage d (rows, cols))] at the scenario's map times; row 0
// is the lowest y and column 0 the lowest x, as in the .npy files.
pybind11::list map_arrays(const sim::Scenario& scenario, const sim::RunLog& log);

// [(t_s, {agent id: estimate Î (rows, cols)})] at the map times where the run saw the agents'
// estimates (in-process coverage tasks, as estimate_<id>_<t>.npy); empty otherwise.
pybind11::list estimate_arrays(const sim::Scenario& scenario, const sim::RunLog& log);

// None without a communication graph; else the columns of connectivity.csv, with the agents'
// estimates as one (steps, agents) array `lambda2_estimates` (columns in `agent_ids` order).
pybind11::object connectivity_arrays(const sim::RunLog& log);

}  // namespace dfcov::python
