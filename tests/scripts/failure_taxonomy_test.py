"""scripts/failure_taxonomy.py on a hand-made eval folder whose failures' classes are known (run by ctest)."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "failure_taxonomy.py")
T0 = 100.0


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def straight(t_begin, t_end, p_begin, p_end, step=0.2):
    """Samples every step s of a straight motion (t, x, y)."""
    samples = []
    n = round((t_end - t_begin) / step)
    for k in range(n + 1):
        f = k / n
        samples.append((t_begin + f * (t_end - t_begin), p_begin[0] + f * (p_end[0] - p_begin[0]),
                        p_begin[1] + f * (p_end[1] - p_begin[1])))
    return samples


def make_folder(directory):
    """Four trials of ST and VO in the simulation's square (start (0, 5), goal (10, 5)):
      0: ST touches at 0.1 s, at (0.15, 5), an obstacle first recorded at 0.2 s (it appeared in between);
      1: ST touches at 5 s near the goal an obstacle recorded since the start;
      2: VO times out (ST reaches the goal);
      3: ST, standing still since 2 s in the middle, is touched at 3 s by an obstacle that jumped there."""
    with open(os.path.join(directory, "batch.info"), "w") as f:
        f.write("parameter=\ngoal_tolerance=0.3\nbatch.seed=1\nbatch.trials=4\nbatch.planners=ST,VO\n"
                "batch.setting.0.value=\nbatch.setting.0.scenario=sim\nbatch.setting.0.description=simulation "
                "10x10 m, 3 obstacles at 1.2-1.8 m/s, seed 1, an obstacle process per trial\n")
    outcome = {("ST", 0): "collision", ("ST", 1): "collision", ("ST", 2): "goal", ("ST", 3): "collision",
               ("VO", 0): "goal", ("VO", 1): "goal", ("VO", 2): "timeout", ("VO", 3): "goal"}
    write_csv(os.path.join(directory, "runs.csv"),
              ["planner", "scenario", "trial", "seed", "start_time", "success", "outcome"],
              [[p, "sim", t, 7, T0, int(o == "goal"), o] for (p, t), o in sorted(outcome.items())])
    paths = {("ST", 0): [(T0, 0.0, 5.0), (T0 + 0.1, 0.15, 5.0)],
             ("ST", 1): [(T0, 0.0, 5.0), (T0 + 5.0, 9.6, 5.0)],
             ("ST", 2): [(T0, 0.0, 5.0), (T0 + 5.4, 9.7, 5.0)],
             ("ST", 3): [(T0, 0.0, 5.0), (T0 + 2.0, 5.0, 5.0), (T0 + 3.0, 5.0, 5.0)]}
    for trial in range(4):
        paths[("VO", trial)] = [(T0, 0.0, 5.0), (T0 + 5.4, 9.7, 5.0)]
    paths[("VO", 2)] = [(T0, 0.0, 5.0), (T0 + 30.0, 1.0, 5.0)]
    write_csv(os.path.join(directory, "trajectories.csv"), ["sweep_value", "planner", "scenario", "trial", "t", "x", "y"],
              [["", p, "sim", tr, t, x, y] for (p, tr), path in sorted(paths.items()) for t, x, y in path])
    scenes = []
    # Trial 0: appears between the samples at 0 and 0.2 s, moving in from the border past the robot.
    scenes += [[0, "a", t, x, y] for t, x, y in straight(T0 + 0.2, T0 + 1.0, (0.2, 5.1), (1.4, 5.5))]
    # Trial 1: in view from the start, at (9.6, 5.3) at 5 s.
    scenes += [[1, "b", t, x, y] for t, x, y in straight(T0, T0 + 6.0, (9.6, 10.3), (9.6, 4.3))]
    # Trial 3: far away until 2.8 s, then (a jump) next to the robot, moving on.
    scenes += [[3, "c", t, x, y] for t, x, y in straight(T0, T0 + 2.8, (1.0, 1.0), (1.0, 2.4))]
    scenes += [[3, "c", t, x, y] for t, x, y in straight(T0 + 3.0, T0 + 4.0, (5.2, 5.0), (6.2, 5.0))]
    write_csv(os.path.join(directory, "scenes.csv"), ["sweep_value", "scenario", "trial", "id", "t", "x", "y"],
              [[""] + ["sim"] + row for row in scenes])


class FailureTaxonomyTest(unittest.TestCase):
    def test_classes_of_known_failures(self):
        with tempfile.TemporaryDirectory() as directory:
            folder = os.path.join(directory, "eval")
            os.mkdir(folder)
            make_folder(folder)
            out = os.path.join(directory, "failures.csv")
            run = subprocess.run([sys.executable, SCRIPT, "--csv", out, folder], capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            with open(out, newline="") as f:
                rows = {(r["planner"], r["trial"]): (r["where"], r["obstacle"], r["standing"])
                        for r in csv.DictReader(f)}
            self.assertEqual(rows, {("ST", "0"): ("departure", "unannounced", ""),
                                    ("ST", "1"): ("at the goal", "seen", ""),
                                    ("ST", "3"): ("on the way", "unannounced", "standing"),
                                    ("VO", "2"): ("timeout", "", "")})
            # The paired table: ST failed three trials VO reached; VO timed out on one ST reached.
            self.assertIn("| VO | 3: ", run.stdout)
            self.assertIn("| 1: 1 timeout |", run.stdout)

    def test_a_folder_without_scenes_is_a_one_line_error(self):
        with tempfile.TemporaryDirectory() as directory:
            run = subprocess.run([sys.executable, SCRIPT, directory], capture_output=True, text=True)
            self.assertEqual(run.returncode, 1)
            self.assertIn("no runs.csv (not a stplan eval or sweep folder)", run.stderr)
            self.assertEqual(run.stderr.count("\n"), 1, run.stderr)


if __name__ == "__main__":
    unittest.main()
