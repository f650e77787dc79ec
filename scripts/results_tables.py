#!/usr/bin/env python3
"""Markdown tables of the results behind every figure, from the folders `stplan sweep` writes.

Usage: /usr/bin/python3 scripts/results_tables.py RESULT_DIR [RESULT_DIR ...] > tables.md
Folders that swept the same parameter are combined into one table (planners as columns); planners run with the
oracle are named NAME-oracle. Each parameter's tables end with a paired comparison of ST against every other
planner on the same trials: per point and pooled, the trials ST reached the goal in and the other did not, the
reverse, and the two-sided exact sign (McNemar) test's p-value. Folders run with --set ceiling=true add a
"feasible" column (the fraction of trials for which a path to the goal against the ground truth was found: a lower
bound on what any planner could reach) and, per planner, the trials it failed that were feasible.
"""
import csv
import math
import os
import sys
from collections import OrderedDict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_results import LABELS, SHORT, batch_info, feasible_rates, load, read_csv, seconds  # noqa: E402

EARLY = 0.5  # s: a collision this soon after the start is counted as one at the start


def point_of(r, parameter):
    """The sweep point of a summary or runs row: its value of the swept setting, or its scenario (a sequence sweep,
    or a plain eval)."""
    return r[parameter] if parameter and parameter in r else r["scenario"]


def early_collisions(directory, info, runs):
    """Collisions within EARLY s of the trial's start, per planner (NAME-oracle for oracle batches): the robot
    was still at the start, on the square's edge, where re-entering obstacles appear unannounced. A trial's end
    is the last sample of its executed path; info is the folder's batch_info, runs its runs.csv rows."""
    parameter = info.get("parameter", "")
    last = {}
    with open(os.path.join(directory, "trajectories.csv"), newline="") as f:
        for r in csv.DictReader(f):
            last[(r["sweep_value"], r["planner"], r["trial"])] = float(r["t"])
    suffix = "-oracle" if info.get("oracle") == "true" else ""
    counts = {}
    for r in runs:
        if r["outcome"] != "collision":
            continue
        end = last.get((r[parameter] if parameter else "", r["planner"], r["trial"]))
        if end is not None and end - float(r["start_time"]) < EARLY:
            name = r["planner"] + suffix
            counts[name] = counts.get(name, 0) + 1
    return counts


REFERENCE = "ST"  # the planner the paired comparison is about


EXACT_SIGN_TEST_PAIRS = 1000


def binomial_tail(n, k):
    """P(X <= k) for X ~ Binomial(n, 1/2). Exactly, in integers, for n <= EXACT_SIGN_TEST_PAIRS; beyond, in log space
    from the largest term down until the terms no longer change the sum, so that the cost stays a few thousand terms
    away from the centre and at most k + 1 at it (big-integer binomials of n = 1e6 took hours)."""
    if n <= EXACT_SIGN_TEST_PAIRS:
        return sum(math.comb(n, i) for i in range(k + 1)) / 2 ** n
    log_half_n = n * math.log(2.0)

    def log_term(i):
        return math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1) - log_half_n

    top = log_term(k)
    total = 0.0
    for i in range(k, -1, -1):
        relative = math.exp(log_term(i) - top)
        total += relative
        if relative < 1e-17 * total:
            break
    return math.exp(top) * total


def sign_test_p(b, c):
    """Two-sided sign test (McNemar's test on the discordant pairs): the probability, if either planner is as likely
    as the other to be the one that succeeds in a discordant pair, of a split at least as uneven as b : c. Exact up
    to EXACT_SIGN_TEST_PAIRS discordant pairs, to double precision beyond (binomial_tail)."""
    n = b + c
    if n == 0:
        return 1.0
    return min(1.0, 2.0 * binomial_tail(n, min(b, c)))


def trial_successes(info, runs):
    """{(point, trial): {planner: success}} from a folder's runs.csv rows (point_of); planners of an oracle batch
    are named NAME-oracle."""
    parameter = info.get("parameter", "")
    suffix = "-oracle" if info.get("oracle") == "true" else ""
    outcomes = {}
    for r in runs:
        outcomes.setdefault((point_of(r, parameter), int(r["trial"])), {})[r["planner"] + suffix] = r["success"] == "1"
    return outcomes


def trial_feasibility(info, runs):
    """{(point, trial): feasible} from a folder's runs.csv rows that carry the ceiling's answer."""
    parameter = info.get("parameter", "")
    return {(point_of(r, parameter), int(r["trial"])): r["feasible"] == "1" for r in runs if r.get("feasible")}


def print_failed_but_feasible(outcomes, feasible, planners, values):
    """Per planner, the trials it failed for which the ceiling found a path: the room it left."""
    if not feasible:
        return
    print("Failed but feasible: trials a planner did not bring to the goal although the ceiling found a path "
          "(point/trial; the ceiling covers only the points where it was run):\n")
    print("| planner | failed | of which feasible | trials |")
    print("|---|---|---|---|")
    for p in planners:
        failed = [(point, trial) for (point, trial), by in outcomes.items()
                  if point in values and p in by and not by[p] and (point, trial) in feasible]
        room = sorted((values.index(point), trial, point) for point, trial in failed if feasible[(point, trial)])
        listed = ", ".join(f"{SHORT.get(point, point)}/{trial}" for _, trial, point in room[:30])
        more = f" and {len(room) - 30} more" if len(room) > 30 else ""
        print(f"| {p} | {len(failed)} | {len(room)} | {listed}{more} |")
    print()


def paired_counts(outcomes, points, other):
    """(ST succeeded where other failed, the reverse, pairs) over the trials of points that both ran."""
    b = c = n = 0
    for (point, _trial), by_planner in outcomes.items():
        if point not in points or REFERENCE not in by_planner or other not in by_planner:
            continue
        n += 1
        b += by_planner[REFERENCE] and not by_planner[other]
        c += by_planner[other] and not by_planner[REFERENCE]
    return b, c, n


def print_paired(parameter, outcomes, planners, values):
    """The paired comparison table of ST against each other planner, per point and pooled."""
    others = [p for p in planners if p != REFERENCE]
    if REFERENCE not in planners or not others:
        return
    print(f"Paired on the same trials: {REFERENCE} reached the goal where the other did not / the reverse "
          "(two-sided exact sign test p; pairs):\n")
    print("| " + (LABELS.get(parameter, parameter) or "scenario") + " | " +
          " | ".join(f"vs {p}" for p in others) + " |")
    print("|---" * (len(others) + 1) + "|")
    for label, points in [(SHORT.get(v, v), {v}) for v in values] + [("pooled", set(values))]:
        cells = []
        for p in others:
            b, c, n = paired_counts(outcomes, points, p)
            cells.append(f"{b} / {c} (p {sign_test_p(b, c):.2g}; {n})" if n else "")
        print(f"| {label} | " + " | ".join(cells) + " |")
    print()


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
    outcomes_by_parameter = {}
    feasible_by_parameter = {}
    for directory in sys.argv[1:]:
        parameter, rows = load(directory)
        by_parameter.setdefault(parameter, []).extend(rows)
        info = batch_info(directory)
        runs = read_csv(os.path.join(directory, "runs.csv"))
        early_by_parameter.setdefault(parameter, {}).update(early_collisions(directory, info, runs))
        outcomes = outcomes_by_parameter.setdefault(parameter, {})
        for point, by_planner in trial_successes(info, runs).items():
            outcomes.setdefault(point, {}).update(by_planner)
        feasible_by_parameter.setdefault(parameter, {}).update(trial_feasibility(info, runs))
    for parameter, rows in by_parameter.items():
        planners = list(OrderedDict((r["planner"], True) for r in rows))
        values = list(OrderedDict((point_of(r, parameter), True) for r in rows))
        print(f"### {LABELS.get(parameter, parameter or 'evaluation')}\n")
        print(f"Each cell: success rate [Wilson 95 % interval]; mean time cost (a failure counts "
              f"{seconds(rows, 'max_time')}). "
              "Trials per cell: " + ", ".join(f"{p} {next(r['trials'] for r in rows if r['planner'] == p)}"
                                              for p in planners) + ".\n")
        ceiling = feasible_rates(rows, lambda r: point_of(r, parameter))
        print("| " + (LABELS.get(parameter, parameter) or "scenario") + " | " + " | ".join(planners) +
              (" | feasible |" if ceiling else " |"))
        print("|---" * (len(planners) + 1 + bool(ceiling)) + "|")
        for v in values:
            cells = []
            for p in planners:
                match = [r for r in rows if r["planner"] == p and point_of(r, parameter) == v]
                cells.append(cell(match[0]) if match else "")
            if ceiling:
                cells.append(f"{ceiling[v]:.0f}%" if v in ceiling else "")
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
        print_failed_but_feasible(outcomes_by_parameter.get(parameter, {}), feasible_by_parameter.get(parameter, {}),
                                  planners, values)
        print_paired(parameter, outcomes_by_parameter.get(parameter, {}), planners, values)


if __name__ == "__main__":
    main()
