"""What the scripts' work may grow to is bounded by their inputs' length (run by ctest): the sign test's tail beyond
its exact range, the closest approach along a long path, and the GIF options."""
import math
import os
import subprocess
import sys
import unittest
from fractions import Fraction

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)

import numpy as np  # noqa: E402
from plot_results import MAX_APPROACH_TIMES, Tracks, closest_approach  # noqa: E402
from results_tables import EXACT_SIGN_TEST_PAIRS, binomial_tail, sign_test_p  # noqa: E402


def exact_tail(n, k):
    return float(Fraction(sum(math.comb(n, i) for i in range(k + 1)), 2 ** n))


class SignTest(unittest.TestCase):
    def test_the_log_space_tail_agrees_with_the_exact_one(self):
        for n, k in [(EXACT_SIGN_TEST_PAIRS + 1, 450), (2000, 950), (3000, 1500), (5000, 2400), (4000, 1800)]:
            with self.subTest(n=n, k=k):
                self.assertAlmostEqual(binomial_tail(n, k) / exact_tail(n, k), 1.0, delta=1e-9)

    def test_a_million_pairs_get_an_answer(self):
        self.assertEqual(sign_test_p(500000, 500000), 1.0)
        self.assertAlmostEqual(sign_test_p(499000, 501000), 0.0456, delta=5e-4)  # z = 2.0: 0.0455 normal
        self.assertEqual(sign_test_p(10, 999990), 0.0)

    def test_up_to_its_exact_range_it_is_the_exact_test(self):
        self.assertEqual(sign_test_p(3, 11), min(1.0, 2 * exact_tail(14, 3)))


class ClosestApproach(unittest.TestCase):
    def test_a_day_long_path_is_sampled_at_most_its_bound_of_times(self):
        # A robot standing at the origin for a day, one obstacle passing it at noon at 1 m/s, 0.5 m away.
        path = (np.array([0.0, 86400.0]), np.array([0.0, 0.0]), np.array([0.0, 0.0]))
        rows = [{"id": "7", "t": f"{t}", "x": f"{t - 43200.0}", "y": "0.5"} for t in np.arange(43100.0, 43300.0, 0.2)]
        approach = closest_approach(path, Tracks(rows))
        self.assertIsNotNone(approach)
        self.assertAlmostEqual(approach[3], 0.5, delta=86400.0 / MAX_APPROACH_TIMES)
        self.assertAlmostEqual(approach[0], 43200.0, delta=86400.0 / MAX_APPROACH_TIMES)

    def test_a_short_path_keeps_its_ten_millisecond_step(self):
        path = (np.array([0.0, 2.0]), np.array([0.0, 2.0]), np.array([0.0, 0.0]))
        rows = [{"id": "1", "t": f"{t:.1f}", "x": "1.003", "y": "0.2"} for t in np.arange(0.0, 2.01, 0.2)]
        approach = closest_approach(path, Tracks(rows))
        self.assertAlmostEqual(approach[1][0], 1.0, delta=0.011)


class AnimateOptions(unittest.TestCase):
    def refused(self, *options):
        run = subprocess.run([sys.executable, os.path.join(SCRIPTS, "animate_trial.py"), "/nonexistent", "--planner",
                              "ST", "--trial", "0", *options], capture_output=True, text=True)
        self.assertEqual(run.returncode, 2, run.stderr)
        return run.stderr.strip().splitlines()[-1]

    def test_frames_and_pixels_are_bounded(self):
        self.assertIn("--fps must be in (0, 60], got 1e+09", self.refused("--fps", "1e9"))
        self.assertIn("--fps must be in (0, 60], got 0", self.refused("--fps", "0"))
        self.assertIn("--dpi must be in [10, 300], got 10000", self.refused("--dpi", "10000"))
        self.assertIn("--max-frames must be in [1, 3000], got 100000", self.refused("--max-frames", "100000"))


if __name__ == "__main__":
    unittest.main()
