#!/usr/bin/env python3
"""Markdown tables of the results behind every figure, from the folders `stplan sweep` writes.

Usage: /usr/bin/python3 scripts/results_tables.py RESULT_DIR [RESULT_DIR ...] > tables.md
Folders that swept the same parameter are combined into one table (planners as columns); planners run with the
oracle are named NAME-oracle.
"""
import csv
import os
import sys
from collections import OrderedDict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_results import LABELS, SHORT, batch_info, load, read_csv, seconds  # noqa: E402

EARLY = 0.5  # s: a collision this soon after the start is counted as one at the start


def early_collisions(directory, info):
    """Collisions within EARLY s of the trial's start, per planner (NAME-oracle for oracle batches): the robot
    was still at the start, on the square's edge, where re-entering obstacles appear unannounced. A trial's end
    is the last sample of its executed path; info is the folder's batch_info."""
    parameter = info.get("parameter", "")
    last = {}
    with open(os.path.join(directory, "trajectories.csv"), newline="") as f:
        for r in csv.DictReader(f):
            last[(r["sweep_value"], r["planner"], r["trial"])] = float(r["t"])
    suffix = "-oracle" if info.get("oracle") == "true" else ""
    counts = {}
    for r in read_csv(os.path.join(directory, "runs.csv")):
        if r["outcome"] != "collision":
            continue
        end = last.get((r[parameter] if parameter else "", r["planner"], r["trial"]))
        if end is not None and end - float(r["start_time"]) < EARLY:
            name = r["planner"] + suffix
            counts[name] = counts.get(name, 0) + 1
    return counts


def cell(r):
    rate = 100 * float(r["success_rate"])
    low = 100 * float(r["success_low"])
    high = 100 * float(r["success_high"])
    return f"{rate:.0f}% [{low:.0f}, {high:.0f}]; {float(r['mean_time_cost']):.2f} s"


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: results_tables.py RESULT_DIR [RESULT_DIR ...]")
    by_parameter = OrderedDict()
    early_by_parameter = {}
    for directory in sys.argv[1:]:
        parameter, rows = load(directory)
        by_parameter.setdefault(parameter, []).extend(rows)
        info = batch_info(directory)
        early_by_parameter.setdefault(parameter, {}).update(early_collisions(directory, info))
    for parameter, rows in by_parameter.items():
        planners = list(OrderedDict((r["planner"], True) for r in rows))
        key = "scenario" if parameter == "scenario" else parameter
        values = list(OrderedDict((r[key] if key in r else r["scenario"], True) for r in rows))
        print(f"### {LABELS.get(parameter, parameter or 'evaluation')}\n")
        print(f"Each cell: success rate [Wilson 95 % interval]; mean time cost (a failure counts "
              f"{seconds(rows, 'max_time')}). "
              "Trials per cell: " + ", ".join(f"{p} {next(r['trials'] for r in rows if r['planner'] == p)}"
                                              for p in planners) + ".\n")
        print("| " + (LABELS.get(parameter, parameter) or "scenario") + " | " + " | ".join(planners) + " |")
        print("|---" * (len(planners) + 1) + "|")
        for v in values:
            cells = []
            for p in planners:
                match = [r for r in rows if r["planner"] == p and (r.get(key, r["scenario"]) == v)]
                cells.append(cell(match[0]) if match else "")
            print(f"| {SHORT.get(v, v)} | " + " | ".join(cells) + " |")
        print()
        print(f"Planning time per call, mean / p95 (ms), and fraction of calls over the "
              f"{seconds(rows, 'control_period')} period:\n")
        print("| planner | mean | p95 | front end | back end | deadline misses |")
        print("|---|---|---|---|---|---|")
        for p in planners:
            mine = [r for r in rows if r["planner"] == p]
            n = sum(int(r["trials"]) for r in mine)
            mean = sum(float(r["mean_plan_ms"]) * int(r["trials"]) for r in mine) / n
            p95 = max(float(r["p95_plan_ms"]) for r in mine)
            front = sum(float(r["mean_front_ms"]) * int(r["trials"]) for r in mine) / n
            back = sum(float(r["mean_back_ms"]) * int(r["trials"]) for r in mine) / n
            miss = sum(float(r["deadline_miss_rate"]) * int(r["trials"]) for r in mine) / n
            print(f"| {p} | {mean:.3f} | {p95:.3f} (max over points) | {front:.3f} | {back:.3f} | {100 * miss:.2f}% |")
        print()
        print(f"How the trials ended, over all points (collisions in the first {EARLY} s are counted apart):\n")
        print(f"| planner | trials | goal | collision | of which in the first {EARLY} s | timeout | planner failure |")
        print("|---|---|---|---|---|---|---|")
        early = early_by_parameter.get(parameter, {})
        for p in planners:
            mine = [r for r in rows if r["planner"] == p]
            total = {k: sum(int(r[k]) for r in mine) for k in ("trials", "goals", "collisions", "timeouts",
                                                                  "planner_failures")}
            print(f"| {p} | {total['trials']} | {total['goals']} | {total['collisions']} | {early.get(p, 0)} | "
                  f"{total['timeouts']} | {total['planner_failures']} |")
        print()


if __name__ == "__main__":
    main()
