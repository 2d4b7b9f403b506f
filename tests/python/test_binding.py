"""The Python module dfcov against the real dfsim program: the same scenario, run once through
the binding and once by `dfsim run`, must give the same numbers (in-process runs repeat
exactly), and the loader's refusals must reach Python as dfcov.ScenarioError.

usage: test_binding.py DFSIM WORK_DIR   (PYTHONPATH holds the built module)
Only the standard library and numpy, so it runs wherever the module builds.
"""
import concurrent.futures
import json
import pathlib
import re
import shutil
import subprocess
import sys
import unittest

import numpy as np

import dfcov

DFSIM = ""
WORK = pathlib.Path()

# Small enough to run in well under a second, rows != cols so a transposed grid shows, a
# unicycle among single integrators, and logging every other step so "logged rows" differs
# from "steps".
SCENARIO = """\
name = "python-binding"
description = "tests/python: three agents spreading over a 12 m x 8 m area."

[world]
origin_m = [0.0, 0.0]
size_m = [12.0, 8.0]
cell_m = 0.5

[time]
duration_s = 4.0
period_s = 0.05
log_every_steps = 2

[task]
kind = "uniform"
level = 1.0

[cost]
error = "absolute"
penalty_exponent = 2

[collision]
safety_m = 0.5
detection_m = 1.0

[defaults]
gains = { coverage = 1.0, collision = 1.0 }
limits = { max_speed_mps = 2.0, max_turn_radps = 2.0 }

[output]
task_map_times_s = [0.0, 2.0, 4.0]

[[agents]]
id = 1
dynamics = "single_integrator"
start = [2.0, 2.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }

[[agents]]
id = 2
dynamics = "single_integrator"
start = [4.0, 2.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }

[[agents]]
id = 7
dynamics = "unicycle"
start = [3.0, 4.0, 0.7853981633974483]
adf = { kind = "field_of_view", amplitude = 3.0, sigma_m = 2.0, slope_per_m = 2.0, angle_deg = 90.0 }
"""
ROWS, COLS = 16, 24
AGENT_IDS = [1, 2, 7]
METRICS_COLUMNS = ["t", "xi", "xi_norm", "covered_fraction", "min_pair_distance", "min_obstacle_distance",
                   "collisions", "obstacle_collisions", "xi_reachable", "covered_fraction_reachable"]


def csv_text(value):
    """A float as the simulator's CSV files spell it (report/csv_text.hpp: %.9g)."""
    return "%.9g" % value


def read_csv(path):
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    return header, [line.split(",") for line in lines[1:]]


def map_files(folder, prefix):
    """{t_s: array} of a run folder's <prefix><t>.npy files, whatever the spelling of <t>."""
    out = {}
    for path in folder.glob(prefix + "*.npy"):
        match = re.fullmatch(re.escape(prefix) + r"([0-9.]+)s?\.npy", path.name)
        if match:
            out[float(match.group(1))] = np.load(path)
    return out


def dfsim(*args):
    return subprocess.run([DFSIM, *args], capture_output=True, text=True, check=False)


class AgainstDfsim(unittest.TestCase):
    """One run each way, shared by the tests of this class."""

    @classmethod
    def setUpClass(cls):
        cls.folder = WORK / "against_dfsim"
        shutil.rmtree(cls.folder, ignore_errors=True)
        cls.folder.mkdir(parents=True)
        cls.scenario_file = cls.folder / "scenario_under_test.toml"
        cls.scenario_file.write_text(SCENARIO)
        cls.dfsim_out = cls.folder / "dfsim"
        ran = dfsim("run", str(cls.scenario_file), "--out", str(cls.dfsim_out), "--quiet")
        if ran.returncode != 0:
            raise AssertionError("dfsim run failed:\n" + ran.stdout + ran.stderr)
        cls.python_out = cls.folder / "python"
        cls.scenario = dfcov.load_text(SCENARIO, name=str(cls.scenario_file))
        cls.result = dfcov.run(cls.scenario, out_dir=cls.python_out)

    def test_xi_norm_decreases_to_what_dfsim_gives(self):
        xi_norm = self.result.metrics["xi_norm"]
        self.assertEqual(xi_norm[0], 1.0)
        self.assertLess(xi_norm[-1], 0.9 * xi_norm[0], "the team did not spread out")
        header, rows = read_csv(self.dfsim_out / "metrics.csv")
        self.assertEqual(header, METRICS_COLUMNS)
        self.assertEqual(rows[-1][header.index("xi_norm")], csv_text(xi_norm[-1]))

    def test_every_metric_equals_metrics_csv(self):
        header, rows = read_csv(self.dfsim_out / "metrics.csv")
        self.assertEqual(list(self.result.metrics.keys()), header)
        for k, name in enumerate(header):
            column = self.result.metrics[name]
            self.assertEqual(column.dtype, np.float64, name)
            self.assertEqual(column.shape, (len(rows),), name)
            # %.9g spells the integer columns (collisions) as the CSV does too.
            self.assertEqual([csv_text(v) for v in column], [row[k] for row in rows], name)

    def test_tracks_equal_agents_csv(self):
        header, rows = read_csv(self.dfsim_out / "agents.csv")
        self.assertEqual(sorted(self.result.tracks.keys()), AGENT_IDS)
        logged_steps = len(self.result.metrics["t"])
        self.assertEqual(logged_steps, 41)  # steps 0, 2, ..., 80
        for agent_id, track in self.result.tracks.items():
            mine = [row for row in rows if row[header.index("id")] == str(agent_id)]
            self.assertEqual(len(mine), logged_steps)
            for name in ("t", "x", "y", "theta", "estimate_error", "energy", "speed_mps"):
                self.assertEqual(track[name].dtype, np.float64, name)
                self.assertEqual(track[name].shape, (logged_steps,), name)
                self.assertEqual([csv_text(v) for v in track[name]], [row[header.index(name)] for row in mine], name)
            self.assertEqual(track["mode"].shape, (logged_steps,))
            self.assertEqual(list(track["mode"]), [row[header.index("mode")] for row in mine])
        np.testing.assert_array_equal(self.result.tracks[1]["t"], self.result.metrics["t"])

    def test_maps_equal_the_npy_files(self):
        self.assertEqual([m[0] for m in self.result.maps], [0.0, 2.0, 4.0])
        desired_files = map_files(self.dfsim_out, "task_map_")
        coverage_files = map_files(self.dfsim_out, "ctdf_")
        self.assertEqual(sorted(desired_files), [0.0, 2.0, 4.0])
        for t_s, desired, coverage in self.result.maps:
            for grid in (desired, coverage):
                self.assertEqual(grid.shape, (ROWS, COLS))
                self.assertEqual(grid.dtype, np.float64)
            np.testing.assert_array_equal(desired, desired_files[t_s])
            np.testing.assert_array_equal(coverage, coverage_files[t_s])
        self.assertTrue(np.all(self.result.maps[0][1] == 1.0), "a uniform task asks d* = 1 everywhere")
        self.assertFalse(np.array_equal(self.result.maps[0][2], self.result.maps[-1][2]), "coverage never changed")

    def test_summary_is_summary_json(self):
        with open(self.dfsim_out / "summary.json") as f:
            expected = json.load(f)
        summary = self.result.summary
        self.assertEqual(set(summary), set(expected))
        # Only the clock differs between two runs of the same scenario.
        for key in ("wall_time_s", "real_time_factor"):
            del summary[key], expected[key]
        self.assertEqual(summary, expected)

    def test_out_dir_gets_the_files_dfsim_writes(self):
        self.assertIn(str(self.python_out / "metrics.csv"), self.result.files)
        for name in ("metrics.csv", "agents.csv", "scenario.toml"):
            self.assertEqual((self.python_out / name).read_bytes(), (self.dfsim_out / name).read_bytes(), name)
        written = sorted(p.name for p in self.python_out.iterdir())
        self.assertEqual(written, sorted(p.name for p in self.dfsim_out.iterdir()))

    def test_no_connectivity_without_a_graph(self):
        self.assertIsNone(self.result.connectivity)
        self.assertIsNone(self.result.summary["connectivity"])


class Estimates(unittest.TestCase):
    """Each agent's own estimate at the map times of a coverage task, as dfsim saves them."""

    def test_estimates_equal_dfsim_estimate_files(self):
        path = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "effective_coverage_small.toml"
        out = WORK / "estimates_dfsim"
        shutil.rmtree(out, ignore_errors=True)
        ran = dfsim("run", str(path), "--out", str(out), "--quiet")
        self.assertEqual(ran.returncode, 0, ran.stdout + ran.stderr)
        result = dfcov.load(path).run()
        self.assertEqual([t_s for t_s, _ in result.estimates], [t_s for t_s, _, _ in result.maps])
        for t_s, by_agent in result.estimates:
            self.assertEqual(sorted(by_agent), sorted(result.tracks))
            for agent_id, estimate in by_agent.items():
                files = map_files(out, "estimate_%d_" % agent_id)
                np.testing.assert_array_equal(estimate, files[t_s])
        _, first = result.estimates[0]
        _, last = result.estimates[-1]
        for agent_id in first:
            self.assertGreater(last[agent_id].sum(), first[agent_id].sum(), "an estimate never grew")

    def test_a_deployment_has_no_estimates(self):
        self.assertEqual(dfcov.load_text(SCENARIO).run().estimates, [])


class Overrides(unittest.TestCase):
    def test_max_speed_changes_the_run_and_holds(self):
        fast = dfcov.load_text(SCENARIO).run()
        slow_scenario = dfcov.load_text(SCENARIO, overrides={"defaults.limits.max_speed_mps": 0.2})
        self.assertEqual(slow_scenario.overrides, ["defaults.limits.max_speed_mps=0.2"])
        slow = slow_scenario.run()
        self.assertGreater(slow.metrics["xi_norm"][-1], fast.metrics["xi_norm"][-1] + 0.01)
        for track in slow.tracks.values():
            self.assertLessEqual(track["speed_mps"].max(), 0.2 + 1e-9)
        self.assertGreater(max(t["speed_mps"].max() for t in fast.tracks.values()), 0.2)
        self.assertEqual(slow.summary["overrides"], ["defaults.limits.max_speed_mps=0.2"])

    def test_list_and_dict_forms_agree_and_equal_dfsim_set(self):
        folder = WORK / "overrides"
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        path = folder / "scenario.toml"
        path.write_text(SCENARIO)
        # NumPy scalars, as a sweep over np.linspace would give them.
        as_dict = dfcov.load(path, overrides={"defaults.limits.max_speed_mps": np.float64(0.5), "task.level": np.int64(2)})
        as_list = dfcov.load(str(path), overrides=["defaults.limits.max_speed_mps=0.5", "task.level=2"])
        self.assertEqual(as_dict.source_text, as_list.source_text)
        ran = dfsim("run", str(path), "--out", str(folder / "dfsim"), "--quiet",
                    "--set", "defaults.limits.max_speed_mps=0.5", "--set", "task.level=2")
        self.assertEqual(ran.returncode, 0, ran.stderr)
        result = as_list.run()
        header, rows = read_csv(folder / "dfsim" / "metrics.csv")
        self.assertEqual([csv_text(v) for v in result.metrics["xi"]], [row[header.index("xi")] for row in rows])
        self.assertTrue(np.all(result.maps[0][1] == 2.0), "task.level = 2 did not reach d*")

    def test_radio_range_gives_connectivity_csv(self):
        folder = WORK / "radio"
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        path = folder / "scenario.toml"
        path.write_text(SCENARIO)
        ran = dfsim("run", str(path), "--out", str(folder / "dfsim"), "--quiet", "--set", "comms.range_m=20.0")
        self.assertEqual(ran.returncode, 0, ran.stderr)
        result = dfcov.load(path, overrides={"comms.range_m": 20.0}).run()
        graph = result.connectivity
        self.assertIsNotNone(graph)
        header, rows = read_csv(folder / "dfsim" / "connectivity.csv")
        logged_steps = len(result.metrics["t"])
        self.assertEqual(len(rows), logged_steps)
        for name in ("t", "lambda2_true", "min_distance_m", "max_distance_m"):
            self.assertEqual([csv_text(v) for v in graph[name]], [row[header.index(name)] for row in rows], name)
        self.assertEqual(graph["lambda2_estimates"].shape, (logged_steps, len(AGENT_IDS)))
        for i, agent_id in enumerate(AGENT_IDS):
            column = [row[header.index("lambda2_estimate_%d" % agent_id)] for row in rows]
            self.assertEqual(["" if np.isnan(v) else csv_text(v) for v in graph["lambda2_estimates"][:, i]], column)
        self.assertGreater(graph["lambda2_true"][0], 0.0, "the team starts connected")

    def test_unknown_key_raises_with_the_loaders_message(self):
        with self.assertRaises(dfcov.ScenarioError) as caught:
            dfcov.load_text(SCENARIO, name="unknown.toml", overrides={"task.no_such_key": 1})
        message = str(caught.exception)
        self.assertIn("no_such_key", message)
        path = WORK / "unknown.toml"
        path.write_text(SCENARIO)
        checked = dfsim("check", str(path), "--set", "task.no_such_key=1")
        self.assertNotEqual(checked.returncode, 0)
        # dfsim prints the same lines, naming the file it was given.
        self.assertEqual(checked.stderr.strip().replace(str(path), "unknown.toml"), message)

    def test_malformed_override_raises(self):
        with self.assertRaises(dfcov.ScenarioError) as caught:
            dfcov.load_text(SCENARIO, overrides=["task.level"])
        self.assertIn("expected KEY=VALUE", str(caught.exception))
        with self.assertRaises(TypeError):
            dfcov.load_text(SCENARIO, overrides={"task.level": object()})


class Threads(unittest.TestCase):
    def test_runs_in_threads_equal_runs_in_turn(self):
        # run() releases the GIL (docs/python.md): runs side by side must not disturb each other.
        scenarios = [dfcov.load_text(SCENARIO, overrides={"defaults.limits.max_speed_mps": v}) for v in (0.3, 1.0, 2.0)]
        in_turn = [s.run() for s in scenarios]
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            side_by_side = list(pool.map(lambda s: s.run(), scenarios))
        for a, b in zip(in_turn, side_by_side):
            for name in METRICS_COLUMNS:
                np.testing.assert_array_equal(a.metrics[name], b.metrics[name])
            for (_, _, coverage_a), (_, _, coverage_b) in zip(a.maps, b.maps):
                np.testing.assert_array_equal(coverage_a, coverage_b)


class BrokenScenarios(unittest.TestCase):
    def test_bad_value_names_line_and_column(self):
        broken = SCENARIO.replace("cell_m = 0.5", "cell_m = -0.5")
        line = broken.splitlines().index("cell_m = -0.5") + 1
        with self.assertRaises(dfcov.ScenarioError) as caught:
            dfcov.load_text(broken, name="broken.toml")
        error = caught.exception
        self.assertIsInstance(error, ValueError)
        self.assertRegex(str(error), r"^broken\.toml:%d:\d+: " % line)
        self.assertIn("cell_m", str(error))
        file, err_line, column, message = error.errors[0]
        self.assertEqual((file, err_line), ("broken.toml", line))
        self.assertGreater(column, 0)
        self.assertIn(message, str(error))

    def test_toml_syntax_error_names_line_and_column(self):
        broken = SCENARIO.replace("level = 1.0", "level = = 1.0")
        line = broken.splitlines().index("level = = 1.0") + 1
        with self.assertRaisesRegex(dfcov.ScenarioError, r"<text>:%d:\d+: TOML syntax error" % line):
            dfcov.load_text(broken)

    def test_missing_file(self):
        with self.assertRaisesRegex(dfcov.ScenarioError, "cannot read the scenario file"):
            dfcov.load(WORK / "no_such_scenario.toml")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    DFSIM = sys.argv[1]
    WORK = pathlib.Path(sys.argv[2])
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=[sys.argv[0], "-v"])
