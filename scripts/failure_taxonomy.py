#!/usr/bin/env python3
"""Where and why the planners of `stplan eval` / `stplan sweep` folders failed: every failed trial that recorded its
scene (`--set recorded_trials=N`; trials 0-2 by default) gets a class, and the classes are counted per planner.

Usage: /usr/bin/python3 scripts/failure_taxonomy.py [--reference ST] [--seen 0.5] [--csv FILE] DIR [DIR ...]

A failure's class has three parts, joined by " / ":
  - when and where: "departure" (a collision within EARLY s of the start), "at the goal" (within NEAR_GOAL m of the
    goal's tolerance circle), "at the start" (within NEAR_START m of the start, later), "on the way"; or the outcome
    itself for a timeout or a planner failure;
  - the obstacle it touched (from scenes.csv, the true obstacles every 0.2 s): "unannounced" if it had been in view
    (recorded continuously, without a jump) for less than --seen s at the contact, which no prediction from
    observations can have foreseen (an obstacle re-entering the simulation's square, a pedestrian whose track
    starts), else "seen";
  - "standing" if the robot moved less than STANDING m in the STANDING_WINDOW s before the contact.
Then, for --reference (ST), the trials it failed where each other planner succeeded and the reverse, by class: the
failures that tell planners apart. --csv writes one line per failed trial with its class parts.

The contacting obstacle is the recorded obstacle nearest the robot at the contact time, its position interpolated
between the 0.2 s samples (or, across a jump or before its first sample, extrapolated from the samples after).
"""
import argparse
import csv
import math
import os
import sys
from collections import Counter, defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_results import MAX_GAP, MAX_SPEED, batch_info, read_csv, scene_geometry  # noqa: E402

EARLY = 0.5  # s, as results_tables.py: a collision this soon after the start is one at the start
NEAR_GOAL = 1.0  # m beyond the goal tolerance
NEAR_START = 1.0  # m
STANDING = 0.1  # m
STANDING_WINDOW = 0.5  # s


def point_of(row, parameter):
    """A row's sweep point: its value of the swept setting, or its scenario."""
    return row[parameter] if parameter and parameter in row else row["scenario"]


class ObstacleRuns:
    """One trial's recorded obstacles as runs: stretches of samples without a gap or a jump."""

    def __init__(self, samples):
        self.runs = []  # (id, [(t, x, y), ...])
        for oid, points in samples.items():
            points.sort()
            run = [points[0]]
            for a, b in zip(points, points[1:]):
                dt = b[0] - a[0]
                if dt > MAX_GAP or dt <= 0 or math.hypot(b[1] - a[1], b[2] - a[2]) / dt > MAX_SPEED:
                    self.runs.append((oid, run))
                    run = []
                run.append(b)
            self.runs.append((oid, run))

    def contact(self, t, x, y, t0):
        """(distance, id, seconds in view) of the run nearest (x, y) at time t; a run recorded from the trial's
        start t0 on was in view before it (infinitely long)."""
        best = None
        for oid, run in self.runs:
            position = self.position_at(run, t)
            if position is None:
                continue
            d = math.hypot(position[0] - x, position[1] - y)
            if best is None or d < best[0]:
                seen = math.inf if run[0][0] <= t0 + 1e-6 else max(0.0, t - run[0][0])
                best = (d, oid, seen)
        return best

    @staticmethod
    def position_at(run, t):
        """The run's position at t: interpolated inside it, extrapolated back from its first two samples up to
        MAX_GAP s before it (an obstacle that appeared between two samples), else None."""
        if t > run[-1][0] + 1e-9:
            return None
        if t < run[0][0]:
            if run[0][0] - t > MAX_GAP:
                return None
            if len(run) < 2:
                return (run[0][1], run[0][2])
            (ta, xa, ya), (tb, xb, yb) = run[0], run[1]
            f = (t - ta) / (tb - ta)
            return (xa + f * (xb - xa), ya + f * (yb - ya))
        for (ta, xa, ya), (tb, xb, yb) in zip(run, run[1:]):
            if ta <= t <= tb:
                f = (t - ta) / (tb - ta) if tb > ta else 0.0
                return (xa + f * (xb - xa), ya + f * (yb - ya))
        return (run[-1][1], run[-1][2])


def classify_folder(directory, seen_threshold):
    """[(planner, point, trial, parts)] for every failed trial of the folder whose scene is recorded (and every
    timeout and planner failure), and every trial's success: {(planner, point, trial): success}."""
    info = batch_info(directory)
    parameter = info.get("parameter", "")
    runs = read_csv(os.path.join(directory, "runs.csv"))
    outcomes = {(r["planner"], point_of(r, parameter), r["trial"]): r["success"] == "1" for r in runs}
    paths = defaultdict(list)
    for r in read_csv(os.path.join(directory, "trajectories.csv")):
        point = r["sweep_value"] if parameter else r["scenario"]
        paths[(r["planner"], point, r["trial"])].append((float(r["t"]), float(r["x"]), float(r["y"])))
    scenes = defaultdict(lambda: defaultdict(list))
    for r in read_csv(os.path.join(directory, "scenes.csv")):
        point = r["sweep_value"] if parameter else r["scenario"]
        scenes[(point, r["trial"])][r["id"]].append((float(r["t"]), float(r["x"]), float(r["y"])))
    obstacles = {key: ObstacleRuns(samples) for key, samples in scenes.items()}
    failures = []
    for r in runs:
        if r["success"] == "1":
            continue
        point = point_of(r, parameter)
        key = (point, r["trial"])
        if key not in obstacles and r["outcome"] == "collision":
            continue  # scene not recorded
        path = sorted(paths[(r["planner"], point, r["trial"])])
        failures.append((r["planner"], point, r["trial"],
                         classify(r, path, obstacles.get(key), info, point, seen_threshold)))
    return failures, outcomes


def classify(row, path, obstacles, info, point, seen_threshold):
    """The class parts of one failed trial."""
    if row["outcome"] != "collision" or not path:
        return [row["outcome"]]
    geometry = scene_geometry(info, row["scenario"], point if info.get("parameter", "") else "")
    tc, xc, yc = path[-1]
    t0 = float(row["start_time"])
    start = geometry["start"] or (path[0][1], path[0][2])
    goal = geometry["goal"]
    if tc - t0 < EARLY:
        where = "departure"
    elif goal is not None and math.hypot(xc - goal[0], yc - goal[1]) < geometry["goal_tolerance"] + NEAR_GOAL:
        where = "at the goal"
    elif math.hypot(xc - start[0], yc - start[1]) < NEAR_START:
        where = "at the start"
    else:
        where = "on the way"
    parts = [where]
    contact = obstacles.contact(tc, xc, yc, t0) if obstacles is not None else None
    if contact is None:
        parts.append("no obstacle recorded")
    else:
        parts.append("unannounced" if contact[2] < seen_threshold else "seen")
    before = [p for p in path if p[0] <= tc - STANDING_WINDOW + 1e-9]
    if before and math.hypot(xc - before[-1][1], yc - before[-1][2]) < STANDING:
        parts.append("standing")
    return parts


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--reference", default="ST")
    parser.add_argument("--seen", type=float, default=0.5,
                        help="an obstacle in view for less than this long at the contact is unannounced (s)")
    parser.add_argument("--csv", help="write one line per classified failure to this file")
    args = parser.parse_args()
    classes = defaultdict(Counter)
    failed = {}
    outcomes = {}
    for folder in args.folders:
        for name in ("runs.csv", "trajectories.csv", "scenes.csv"):
            if not os.path.exists(os.path.join(folder, name)):
                sys.exit(f"failure_taxonomy.py: {folder}: no {name} (not a stplan eval or sweep folder)")
        found, results = classify_folder(folder, args.seen)
        for planner, point, trial, parts in found:
            classes[planner][" / ".join(parts)] += 1
            failed[(folder, planner, point, trial)] = parts
        outcomes.update({(folder,) + k: v for k, v in results.items()})
    planners = sorted(classes, key=lambda p: (p != args.reference, p))
    print("| planner | failures | class | count |")
    print("|---|---|---|---|")
    for planner in planners:
        total = sum(classes[planner].values())
        for i, (name, count) in enumerate(classes[planner].most_common()):
            print(f"| {planner if i == 0 else ''} | {total if i == 0 else ''} | {name} | {count} |")
    if any(k[1] == args.reference for k in failed):
        print(f"\nFailures that tell {args.reference} from each planner (the other succeeded on the same trial):")
        print(f"\n| planner | {args.reference} failed, it succeeded | it failed, {args.reference} succeeded |")
        print("|---|---|---|")
        for planner in planners:
            if planner == args.reference:
                continue
            mine, theirs = Counter(), Counter()
            for (folder, p, point, trial), parts in failed.items():
                other = planner if p == args.reference else args.reference
                if p not in (args.reference, planner) or not outcomes.get((folder, other, point, trial), False):
                    continue
                (mine if p == args.reference else theirs)[" / ".join(parts)] += 1
            text = lambda c: f"{sum(c.values())}: " + ", ".join(f"{n} {k}" for k, n in c.most_common())
            print(f"| {planner} | {text(mine)} | {text(theirs)} |")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["folder", "planner", "point", "trial", "where", "obstacle", "standing"])
            for (folder, planner, point, trial), parts in sorted(failed.items()):
                w.writerow([folder, planner, point, trial, parts[0], parts[1] if len(parts) > 1 else "",
                            "standing" if "standing" in parts else ""])


if __name__ == "__main__":
    main()
