#!/usr/bin/env python3
"""ST against the best of VO, DC and ST-FE at every point of a reproduction (docs/RESULTS.md's criterion).

For each simulation sweep and the sequences of a `scripts/reproduce.sh` output folder: the successes of ST, ST-FE,
VO, DC and ST-oracle at every point, whether ST is at least the best of VO, DC and ST-FE minus one trial, and ST
paired against each of them on the same trials (ST reached the goal where the other did not / the reverse, with a
two-sided exact sign test), per sweep and pooled over the 17 simulation points.

Usage: /usr/bin/python3 scripts/st_against_best.py RESULTS_DIR
"""
import collections
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_tables import sign_test_p  # noqa: E402

SIM = ["sim_obstacles", "sim_safe_distance", "sim_v_max"]
OTHERS = ["VO", "DC", "ST-FE"]


def successes(directory, group):
    """{(point, planner): {trial: 0 or 1}} of a sweep folder and its _oracle folder (as ST-oracle)."""
    result = collections.defaultdict(dict)
    for name, rename in ((group, None), (group + "_oracle", "ST-oracle")):
        with open(f"{directory}/{name}/runs.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        point = next(iter(rows[0])) if rows else ""
        for r in rows:
            result[(r[point], rename or r["planner"])][int(r["trial"])] = int(r["success"])
    return result


def paired(succ, point, other, counts):
    for trial, st in succ[(point, "ST")].items():
        o = succ[(point, other)].get(trial)
        if o is not None:
            counts[(other, "ST")] += st and not o
            counts[(other, other)] += o and not st


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: st_against_best.py RESULTS_DIR")
    directory = sys.argv[1]
    simulation = collections.Counter()
    for group in SIM + ["sequences"]:
        succ = successes(directory, group)
        counts = collections.Counter()
        print(f"{group}:")
        points = {p for p, _ in succ}
        for point in sorted(points, key=lambda v: (0, float(v)) if v.replace(".", "").isdigit() else (1, v)):
            s = {pl: sum(succ[(point, pl)].values()) for pl in ["ST"] + OTHERS + ["ST-oracle"]}
            best = max(s[o] for o in OTHERS)
            met = "met" if s["ST"] >= best - 1 else "below"
            print(f"  {point:>14}  ST {s['ST']:3d}  VO {s['VO']:3d}  DC {s['DC']:3d}  ST-FE {s['ST-FE']:3d}  "
                  f"ST-oracle {s['ST-oracle']:3d}  {met}")
            for other in OTHERS:
                paired(succ, point, other, counts)
                if group in SIM:
                    paired(succ, point, other, simulation)
        for other in OTHERS:
            a, b = counts[(other, "ST")], counts[(other, other)]
            print(f"  paired against {other}: ST only {a}, {other} only {b}, p = {sign_test_p(a, b):.3g}")
    print("the 17 simulation points pooled:")
    for other in OTHERS:
        a, b = simulation[(other, "ST")], simulation[(other, other)]
        print(f"  paired against {other}: ST only {a}, {other} only {b}, p = {sign_test_p(a, b):.3g}")


if __name__ == "__main__":
    main()
