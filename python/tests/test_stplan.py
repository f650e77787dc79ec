"""Tests of the Python module stplan (ctest: PythonModule).

Run from a build tree with PYTHONPATH set to the folder of the built module; STPLAN_CLI names the stplan tool of
the same build (to compare evaluate() with `stplan eval`) and STPLAN_TEST_RESOURCES_DIR the tests' resources.
Every seed is fixed; the suite takes a few seconds.
"""

import csv
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

import stplan

CLI = os.environ.get("STPLAN_CLI")
RESOURCES = os.environ.get(
    "STPLAN_TEST_RESOURCES_DIR",
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "resources"))

SQUARE = {"lower": (0.0, 0.0), "upper": (10.0, 10.0)}


def crossing_disc_scenario(radius=0.5):
    """A 10 m square with one disc crossing the straight start-goal line upwards at 1 m/s, so that it reaches the
    line (y = 5) when a robot that left the start at t = 1 at 1.8 m/s reaches x = 5."""
    meet = 1.0 + 5.0 / 1.8
    tracks = np.array([[7, 0.0, 5.0, 5.0 - meet],
                       [7, 20.0, 5.0, 25.0 - meet]])
    return stplan.scenario_from_arrays(tracks, radius, boundary=SQUARE, start=(0.0, 5.0), goal=(10.0, 5.0),
                                       v_max=1.8, trial_time=(1.0, 1.0), name="crossing")


def min_clearance(path, tracks, radius):
    """Exact least distance (minus radius) between a state-time path ((n, 5): x, y, vx, vy, t) and one disc
    whose track ((k, 4): id, t, x, y) is linear between its samples, over the path's time: both motions are
    linear on every interval between the breakpoints of either, and on each the closest approach is closed form."""
    t_path, t_track = path[:, 4], tracks[:, 1]
    times = np.union1d(t_path, t_track[(t_track > t_path[0]) & (t_track < t_path[-1])])
    robot = np.column_stack([np.interp(times, t_path, path[:, 0]), np.interp(times, t_path, path[:, 1])])
    disc = np.column_stack([np.interp(times, t_track, tracks[:, 2]), np.interp(times, t_track, tracks[:, 3])])
    d0 = robot[:-1] - disc[:-1]
    d1 = robot[1:] - disc[1:]
    w = d1 - d0
    ww = np.einsum("ij,ij->i", w, w)
    tau = np.where(ww > 0, np.clip(-np.einsum("ij,ij->i", d0, w) / np.where(ww > 0, ww, 1.0), 0.0, 1.0), 0.0)
    closest = d0 + tau[:, None] * w
    return float(np.min(np.linalg.norm(closest, axis=1))) - radius


def read_runs_csv(folder):
    with open(os.path.join(folder, "runs.csv"), newline="") as f:
        reader = csv.DictReader(f)
        return reader.fieldnames, list(reader)


class PlannersTest(unittest.TestCase):
    def test_registry_holds_the_papers_planners(self):
        names = stplan.planners()
        for name in ("ST", "ST-FE", "VO", "WG", "DC", "RRTConnect", "RRTstar+TESDF"):
            self.assertIn(name, names)
        described = stplan.planners(describe=True)
        self.assertEqual(list(described), names)
        self.assertIn("velocity obstacles", described["VO"])

    def test_planner_parameters_are_the_declared_ones(self):
        parameters = stplan.planner_parameters("ST")
        self.assertIn("time_step", parameters)
        self.assertIn("tesdf_qc", parameters)
        self.assertEqual(float(parameters["time_step"]), 0.1)


class ScenarioTest(unittest.TestCase):
    def test_sim_with_settings(self):
        sim = stplan.load_scenario("sim", {"obstacles": 5, "safe_distance": 0.5}, seed=2)
        self.assertEqual(sim.name, "sim")
        self.assertEqual(len(sim.radii), 5)
        self.assertTrue(all(r == 0.5 for r in sim.radii.values()))
        self.assertEqual(sim.tracks.shape[1], 4)
        self.assertEqual(sorted(set(sim.tracks[:, 0].astype(int))), sorted(sim.radii))
        np.testing.assert_array_equal(sim.start, [0.0, 5.0])
        np.testing.assert_array_equal(sim.boundary["upper"], [10.0, 10.0])
        self.assertTrue(sim.world_per_trial)
        self.assertFalse(stplan.load_scenario("sim", {"world_per_trial": False}).world_per_trial)

    def test_sequence_and_yaml_by_name_and_path(self):
        students = stplan.load_scenario("students003", {"v_max": 1.2})
        self.assertEqual(students.boundary["shape"], "circle")
        self.assertAlmostEqual(students.boundary["radius"], 7.1)
        self.assertEqual(students.v_max, 1.2)
        t = students.snapshot_times(1)[0]
        seen = students.observe(t)
        self.assertEqual(seen.shape[1], 6)
        self.assertEqual(seen.shape[0], students.obstacles_at(t).shape[0])
        walls = stplan.load_scenario(os.path.join(RESOURCES, "static_polygon.yaml"))
        self.assertEqual(len(walls.polygons), 2)
        self.assertEqual(walls.margins, [0.0, 0.2])
        self.assertEqual(walls.polygons[0].shape, (4, 2))

    def test_arrays_round_trip(self):
        tracks = np.array([[2, 1.0, 3.0, 3.0], [1, 0.0, 1.0, 1.0], [2, 0.0, 2.0, 3.0], [1, 4.0, 1.0, 5.0]])
        square = [(6.0, 6.0), (7.0, 6.0), (7.0, 7.0), (6.0, 7.0)]
        s = stplan.scenario_from_arrays(tracks, {1: 0.4}, boundary={"center": (5.0, 5.0), "radius": 5.0},
                                        start=(0.5, 5.0), goal=(9.5, 5.0), polygons=[np.array(square)],
                                        margins=0.1, safe_distance=0.25)
        # One track per id in the order of first appearance, its samples in time order.
        np.testing.assert_array_equal(s.tracks[:, 0], [2, 2, 1, 1])
        np.testing.assert_array_equal(s.tracks[:, 1], [0.0, 1.0, 0.0, 4.0])
        self.assertEqual(s.radii, {2: 0.25, 1: 0.4})
        np.testing.assert_allclose(s.obstacles_at(2.0), [[1.0, 1.0, 3.0, 0.4]])
        np.testing.assert_allclose(s.observe(2.0), [[1.0, 1.0, 3.0, 0.0, 1.0, 0.4]])
        self.assertEqual(s.margins, [0.1])
        self.assertEqual(s.boundary["shape"], "circle")


class PlanTest(unittest.TestCase):
    def test_st_on_sim(self):
        sim = stplan.load_scenario("sim")
        t = sim.snapshot_times(1, seed=1)[0]
        plan = stplan.plan(sim, "ST", t=t, time_limit=2.0)
        self.assertEqual(plan.status, "exact")
        path = plan.path
        self.assertEqual(path.ndim, 2)
        self.assertEqual(path.shape[1], 5)
        self.assertGreater(path.shape[0], 2)
        np.testing.assert_allclose(path[0], [0.0, 5.0, 0.0, 0.0, t])
        self.assertTrue(np.all(np.diff(path[:, 4]) > 0))
        self.assertLessEqual(np.linalg.norm(path[-1, :2] - sim.goal), 0.3 + 1e-9)
        # Both ends of the planner timed, and inside the call's time.
        self.assertGreater(plan.front_end_ms, 0.0)
        self.assertGreater(plan.back_end_ms, 0.0)
        self.assertLessEqual(plan.front_end_ms + plan.back_end_ms, plan.planning_ms + 1e-6)
        # The default time is the same snapshot; a planner without a back end reports none.
        self.assertEqual(stplan.plan("sim", "ST", time_limit=2.0).time, t)
        vo = stplan.plan(sim, "VO", t=t)
        self.assertEqual(vo.back_end_ms, 0.0)

    def test_a_path_among_arrays_avoids_the_disc(self):
        scenario = crossing_disc_scenario(radius=0.5)
        # The disc blocks the straight line: the straight-line planner finds nothing to give.
        straight = stplan.plan(scenario, "Straight", t=1.0)
        self.assertNotEqual(straight.status, "exact")
        self.assertLess(min_clearance(np.array([[0, 5, 1.8, 0, 1.0], [10, 5, 1.8, 0, 1.0 + 10 / 1.8]]),
                                      scenario.tracks, 0.5), 0.0)
        for planner in ("ST", "VO"):
            plan = stplan.plan(scenario, planner, t=1.0, time_limit=2.0)
            self.assertEqual(plan.status, "exact", planner)
            np.testing.assert_allclose(plan.path[0, :2], [0.0, 5.0])
            self.assertGreaterEqual(min_clearance(plan.path, scenario.tracks, 0.5), -1e-9, planner)
        # At the disc's first sample it is observed at rest; the oracle knows better, and avoids it too.
        oracle = stplan.plan(scenario, "ST", t=0.0, oracle=True, time_limit=2.0)
        self.assertEqual(oracle.status, "exact")
        self.assertGreaterEqual(min_clearance(oracle.path, scenario.tracks, 0.5), -1e-9)

    def test_parameters_reach_the_planner(self):
        sim = stplan.load_scenario("sim")
        coarse = stplan.plan(sim, "ST-FE", parameters={"headings": 8, "allow_wait": False}, time_limit=2.0)
        fine = stplan.plan(sim, "ST-FE", parameters={"headings": 32}, time_limit=2.0)
        self.assertEqual(coarse.status, "exact")
        self.assertEqual(fine.status, "exact")
        self.assertFalse(np.array_equal(coarse.path, fine.path))


class ErrorTest(unittest.TestCase):
    def test_unknown_planner(self):
        with self.assertRaisesRegex(ValueError, r"unknown planner 'NoSuch' \(known: .*\bST\b"):
            stplan.plan("sim", "NoSuch")
        with self.assertRaisesRegex(ValueError, r"unknown planner 'NoSuch'"):
            stplan.evaluate("sim", "ST,NoSuch", trials=1)

    def test_bad_parameter(self):
        with self.assertRaisesRegex(ValueError, r"ST has no parameter 'no_such' \(its parameters: .*time_step"):
            stplan.plan("sim", "ST", parameters={"no_such": 1})
        with self.assertRaisesRegex(ValueError, r"ST parameter time_step=5: .*\[0\.01, 1\] s"):
            stplan.plan("sim", "ST", parameters={"time_step": 5})
        with self.assertRaisesRegex(ValueError, r"VO has no parameter 'headings'"):
            stplan.evaluate("sim", ["VO"], trials=1, settings={"planner.headings": 8})

    def test_bad_settings_and_arrays(self):
        with self.assertRaisesRegex(ValueError, r"^time_limit: must be a number in \[0\.001, 3600\] s, got 0$"):
            stplan.plan("sim", "ST", time_limit=0)
        with self.assertRaisesRegex(ValueError, r"^obstacles: "):
            stplan.load_scenario("sim", {"obstacles": -1})
        with self.assertRaisesRegex(ValueError, r"not an option of scenario sim \(known: obstacles"):
            stplan.load_scenario("sim", {"no_such": 1})
        with self.assertRaisesRegex(ValueError, r"^scenario no_such: unknown scenario"):
            stplan.load_scenario("no_such")
        with self.assertRaisesRegex(ValueError, r"^trials: must be a whole number in \[1, 1000000\]"):
            stplan.evaluate("sim", "ST", trials=0)
        with self.assertRaisesRegex(ValueError, r"^obstacles: a scenario setting, and this scenario is already"):
            stplan.evaluate(crossing_disc_scenario(), "ST", trials=1, settings={"obstacles": 3})
        with self.assertRaisesRegex(ValueError, r"^tracks: expected an \(m, 4\) array of id, t, x, y, got shape"):
            stplan.scenario_from_arrays(np.zeros((2, 3)), boundary=SQUARE, start=(0, 5), goal=(10, 5))
        with self.assertRaisesRegex(ValueError, r"^goal \(11, 5\) is outside the boundary"):
            stplan.scenario_from_arrays([], boundary=SQUARE, start=(0, 5), goal=(11, 5))
        with self.assertRaisesRegex(ValueError, r"^radius: no track has id 2$"):
            stplan.scenario_from_arrays([[1, 0, 1, 1]], {2: 0.3}, boundary=SQUARE, start=(0, 5), goal=(10, 5))
        with self.assertRaisesRegex(ValueError, r"^polygons\[0\]: "):
            stplan.scenario_from_arrays([], boundary=SQUARE, start=(0, 5), goal=(10, 5),
                                        polygons=[[(3, 3), (4, 4), (4, 3), (3, 4)]])
        with self.assertRaisesRegex(ValueError, r"^start: expected two numbers"):
            stplan.plan("sim", "ST", start=(1, 2, 3))


class EvaluateTest(unittest.TestCase):
    # With these, seed 2 gives successes and collisions (ST: goal, collision, goal; WG: three collisions).
    PLANNERS = ["ST", "VO", "WG"]
    SEED = 2
    SETTINGS = {"obstacles": 60, "time_limit": 1.0, "realtime": False}
    CLI_SETS = ["obstacles=60", "time_limit=1", "realtime=false"]

    @unittest.skipUnless(CLI, "STPLAN_CLI names the stplan tool to compare with")
    def test_same_trials_as_stplan_eval(self):
        rows = stplan.evaluate("sim", self.PLANNERS, trials=3, seed=self.SEED, settings=self.SETTINGS)
        self.assertEqual([r["planner"] for r in rows], ["ST"] * 3 + ["VO"] * 3 + ["WG"] * 3)
        self.assertEqual([r["trial"] for r in rows], [0, 1, 2] * 3)
        for row in rows:
            self.assertEqual(tuple(row), stplan.RUNS_COLUMNS)
        self.assertEqual({r["success"] for r in rows}, {True, False})
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "eval")
            command = [CLI, "eval", "--scenario", "sim", "--planner", ",".join(self.PLANNERS), "--trials", "3",
                       "--seed", str(self.SEED), "--out", out]
            for pair in self.CLI_SETS:
                command += ["--set", pair]
            subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            header, cli_rows = read_runs_csv(out)
        self.assertEqual(tuple(header), stplan.RUNS_COLUMNS)
        self.assertEqual(len(cli_rows), len(rows))
        for ours, theirs in zip(rows, cli_rows):
            key = (ours["planner"], ours["trial"])
            self.assertEqual((ours["planner"], str(ours["trial"])), (theirs["planner"], theirs["trial"]))
            self.assertEqual(int(ours["success"]), int(theirs["success"]), key)
            self.assertEqual(ours["outcome"], theirs["outcome"], key)
            self.assertEqual(str(ours["seed"]), theirs["seed"], key)
            for column in ("start_time", "time_cost", "path_length", "min_clearance"):
                self.assertAlmostEqual(ours[column], float(theirs[column]), places=5, msg=(key, column))

    def test_threads_and_details(self):
        scenario = crossing_disc_scenario()
        one = stplan.evaluate(scenario, "VO", trials=2, seed=1, settings={"max_time": 15})
        two = stplan.evaluate(scenario, "VO", trials=2, seed=1, settings={"max_time": 15}, jobs=2, details=True)
        self.assertEqual([r["time_cost"] for r in one], [r["time_cost"] for r in two])
        for row in two:
            self.assertTrue(row["success"])
            self.assertEqual(row["start_time"], 1.0)
            executed = row["executed"]
            self.assertEqual(executed.shape[1], 3)
            np.testing.assert_allclose(executed[0], [0.0, 5.0, 1.0])
            self.assertLessEqual(np.linalg.norm(executed[-1, :2] - scenario.goal), 0.3 + 1e-9)
            self.assertEqual(len(row["plan_ms"]), len(row["front_ms"]))
            self.assertAlmostEqual(row["mean_plan_ms"], float(np.mean(row["plan_ms"])))
            self.assertGreaterEqual(row["min_clearance"], 0.0)
            self.assertTrue(math.isfinite(row["min_clearance"]))


if __name__ == "__main__":
    unittest.main()
