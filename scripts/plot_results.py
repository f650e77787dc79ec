#!/usr/bin/env python3
"""Figures of the paper's experiments, regenerated from the CSVs that `stplan sweep` writes.

  - sweep_<param>.png, the layout of the paper's Fig. 4: success rate (Wilson 95 % bars) and mean time cost
    (95 % bars) against the swept parameter, one line per planner;
  - sequences.png, the layout of Fig. 5: success rate and time cost per ETH/UCY sequence, one bar per planner;
  - trajectory_<sequence>.png, like Fig. 6: the pedestrians' tracks and the robot's executed path during one trial
    (of trials 0-2, the most crowded one that reached the goal), time as colour.

Usage: /usr/bin/python3 scripts/plot_results.py --out FIGURE_DIR RESULT_DIR [RESULT_DIR ...]
Each RESULT_DIR is the --out folder of one `stplan sweep` (or `stplan eval`); folders that swept the same parameter
are combined (for example one with the deterministic planners at 100 trials and one with the sampling planners at
30). A sweep over `scenario` gives the per-sequence figures.
"""
import argparse
import csv
import os
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {
    "obstacles": "number of obstacles",
    "safe_distance": "safe distance C_s (m)",
    "v_max": "robot speed limit v_max (m/s per axis)",
    "scenario": "sequence",
}
SHORT = {
    "students001": "stu001",
    "students003": "stu003",
    "crowds_zara01": "zara01",
    "crowds_zara02": "zara02",
    "crowds_zara03": "zara03",
    "biwi_eth": "biwi_eth",
    "biwi_hotel": "biwi_hotel",
}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# The closed-loop settings the figures and tables quote, at their defaults: what a batch.info that does not record
# them (one written before it recorded every setting) stands for.
DEFAULT_SETTINGS = {"max_time": "30", "control_period": "0.1"}


def batch_info(directory):
    """batch.info as a dict: parameter, then the closed-loop settings (control_period, max_time, oracle, realtime,
    time_limit, ...); max_time and control_period have their defaults when the file does not record them."""
    info = dict(DEFAULT_SETTINGS)
    path = os.path.join(directory, "batch.info")
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                if "=" in line:
                    key, value = line.strip().split("=", 1)
                    info[key] = value
    return info


def with_settings(rows, info):
    """The rows, each given its batch's max_time and control_period (the swept column already holds the setting
    that a sweep varies)."""
    for r in rows:
        for key in DEFAULT_SETTINGS:
            r.setdefault(key, info[key])
    return rows


def seconds(rows, key):
    """A closed-loop setting of the rows in seconds, for a label: "30 s", or "max_time (10, 20 s)" when the rows
    differ in it."""
    values = sorted({float(r[key]) for r in rows})
    if len(values) == 1:
        return f"{values[0]:g} s"
    return f"{key} (" + ", ".join(f"{v:g}" for v in values) + " s)"


def load(directory):
    """The batch's parameter and its summary rows, with their settings (with_settings); planners run with the
    oracle are named NAME-oracle."""
    info = batch_info(directory)
    rows = with_settings(read_csv(os.path.join(directory, "summary_full.csv")), info)
    if info.get("oracle") == "true":
        for r in rows:
            r["planner"] += "-oracle"
    return info.get("parameter", ""), rows


def planner_order(rows):
    order = OrderedDict()
    for r in rows:
        order[r["planner"]] = True
    return list(order)


def plot_sweep(parameter, rows, out):
    planners = planner_order(rows)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.8))
    for planner in planners:
        mine = [r for r in rows if r["planner"] == planner]
        mine.sort(key=lambda r: float(r[parameter]))
        x = [float(r[parameter]) for r in mine]
        rate = [100 * float(r["success_rate"]) for r in mine]
        low = [100 * (float(r["success_rate"]) - float(r["success_low"])) for r in mine]
        high = [100 * (float(r["success_high"]) - float(r["success_rate"])) for r in mine]
        a.errorbar(x, rate, yerr=[low, high], marker="o", capsize=3, label=f"{planner} (n={mine[0]['trials']})")
        cost = [float(r["mean_time_cost"]) for r in mine]
        half = [float(r["time_cost_half_width"]) for r in mine]
        b.errorbar(x, cost, yerr=half, marker="o", capsize=3, label=planner)
    a.set_xlabel(LABELS.get(parameter, parameter))
    a.set_ylabel("success rate (%)")
    a.set_ylim(0, 105)
    a.set_title("success rate (Wilson 95 % interval)")
    b.set_xlabel(LABELS.get(parameter, parameter))
    b.set_ylabel(f"mean time cost (s; a failure counts {seconds(rows, 'max_time')})")
    b.set_title("time cost (95 % interval)")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    # One legend for both panels, below them, where it hides no line.
    handles, labels = a.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, ncol=min(len(planners), 8), loc="lower center")
    fig.suptitle(f"simulation, sweep of {LABELS.get(parameter, parameter)}")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(out, dpi=120)
    plt.close(fig)


def plot_sequences(rows, out):
    planners = planner_order(rows)
    sequences = list(OrderedDict((r["scenario"], True) for r in rows))
    width = 0.8 / max(1, len(planners))
    fig, (a, b) = plt.subplots(2, 1, figsize=(12, 7.5))
    for i, planner in enumerate(planners):
        by = {r["scenario"]: r for r in rows if r["planner"] == planner}
        xs = [j + (i - (len(planners) - 1) / 2) * width for j in range(len(sequences))]
        rate, low, high, cost, half = [], [], [], [], []
        for s in sequences:
            r = by.get(s)
            if r is None:
                rate.append(0), low.append(0), high.append(0), cost.append(0), half.append(0)
                continue
            p = 100 * float(r["success_rate"])
            rate.append(p)
            low.append(p - 100 * float(r["success_low"]))
            high.append(100 * float(r["success_high"]) - p)
            cost.append(float(r["mean_time_cost"]))
            half.append(float(r["time_cost_half_width"]))
        trials = next(iter(by.values()))["trials"] if by else "0"
        a.bar(xs, rate, width, yerr=[low, high], capsize=2, label=f"{planner} (n={trials})")
        b.bar(xs, cost, width, yerr=half, capsize=2, label=planner)
    for ax in (a, b):
        ax.set_xticks(range(len(sequences)))
        ax.set_xticklabels([SHORT.get(s, s) for s in sequences])
        ax.grid(axis="y", alpha=0.3)
    a.set_ylabel("success rate (%)")
    a.set_ylim(0, 105)
    a.set_title("ETH/UCY sequences: success rate (Wilson 95 % interval)")
    b.set_ylabel(f"mean time cost (s; a failure counts {seconds(rows, 'max_time')})")
    b.set_title("time cost (95 % interval)")
    handles, labels = a.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, ncol=len(planners), loc="lower center")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(out, dpi=120)
    plt.close(fig)


def plot_trajectory(scenario, trial, outcome, scene_rows, path_rows, planner, out):
    fig, ax = plt.subplots(figsize=(7, 6))
    t_path = [float(r["t"]) for r in path_rows]
    t0 = t_path[0] if t_path else 0.0
    t1 = t_path[-1] if t_path else t0 + 1.0
    tracks = defaultdict(list)
    for r in scene_rows:
        t = float(r["t"])
        if t0 <= t <= t1:
            tracks[r["id"]].append((t, float(r["x"]), float(r["y"])))
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=max(1e-6, t1 - t0))
    for samples in tracks.values():
        samples.sort()
        xs = [s[1] for s in samples]
        ys = [s[2] for s in samples]
        ax.plot(xs, ys, color="0.75", linewidth=0.8, zorder=1)
        ax.scatter(xs, ys, c=[s[0] - t0 for s in samples], cmap=cmap, norm=norm, s=4, marker="s", zorder=2)
    if path_rows:
        xs = [float(r["x"]) for r in path_rows]
        ys = [float(r["y"]) for r in path_rows]
        ax.plot(xs, ys, color="red", linewidth=1.5, zorder=3, label=f"robot ({planner})")
        sc = ax.scatter(xs, ys, c=[t - t0 for t in t_path], cmap=cmap, norm=norm, s=14, edgecolors="red",
                        linewidths=0.4, zorder=4)
        fig.colorbar(sc, ax=ax, label="time since the trial's start (s)", shrink=0.8)
        ax.plot(xs[0], ys[0], "k^", markersize=8, label="start")
    ax.plot([], [], color="0.75", label="pedestrians (squares: position, colour: time)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    # A scene that is much wider than high (a robot crossing an empty corridor) still gets a readable height.
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    least = 0.4 * max(x1 - x0, y1 - y0)
    if x1 - x0 < least:
        ax.set_xlim((x0 + x1 - least) / 2, (x0 + x1 + least) / 2)
    if y1 - y0 < least:
        ax.set_ylim((y0 + y1 - least) / 2, (y0 + y1 + least) / 2)
    ax.set_title(f"{SHORT.get(scenario, scenario)}: {planner}, trial {trial} ({outcome}), {t1 - t0:.1f} s")
    # At the bottom of the figure, so that it never hides the robot's path.
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=3)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="folder for the PNG files")
    parser.add_argument("--trajectory-planner", default="ST", help="whose path the trajectory figures show")
    parser.add_argument("results", nargs="+", help="result folders of stplan sweep / eval")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    by_parameter = OrderedDict()
    scenes, paths, runs = [], [], []
    for directory in args.results:
        summary = os.path.join(directory, "summary_full.csv")
        if not os.path.exists(summary):
            sys.exit(f"plot_results: {summary}: no such file (is {directory} a stplan sweep output folder?)")
        parameter, rows = load(directory)
        by_parameter.setdefault(parameter, []).extend(rows)
        if parameter == "scenario" and batch_info(directory).get("oracle") != "true":
            scenes.extend(read_csv(os.path.join(directory, "scenes.csv")))
            paths.extend(read_csv(os.path.join(directory, "trajectories.csv")))
            runs.extend(read_csv(os.path.join(directory, "runs.csv")))

    written = []
    for parameter, rows in by_parameter.items():
        if parameter in ("", "scenario"):
            continue
        out = os.path.join(args.out, f"sweep_{parameter}.png")
        plot_sweep(parameter, rows, out)
        written.append(out)
    if "scenario" in by_parameter:
        out = os.path.join(args.out, "sequences.png")
        plot_sequences(by_parameter["scenario"], out)
        written.append(out)
        planners = planner_order(by_parameter["scenario"])
        planner = args.trajectory_planner if args.trajectory_planner in planners else planners[0]
        # Per (scenario, trial): the planner's executed path, the recorded true obstacles and the outcome.
        path_of, scene_of, outcome_of = defaultdict(list), defaultdict(list), {}
        for r in paths:
            if r["planner"] == planner:
                path_of[(r["scenario"], int(r["trial"]))].append(r)
        for r in scenes:
            scene_of[(r["scenario"], int(r["trial"]))].append(r)
        for r in runs:
            if r["planner"] == planner:
                outcome_of[(r["scenario"], int(r["trial"]))] = r["outcome"]

        def crowd(key):
            """Obstacle samples recorded while the robot was under way."""
            path = path_of[key]
            if not path:
                return 0
            t0, t1 = float(path[0]["t"]), float(path[-1]["t"])
            return sum(1 for r in scene_of[key] if t0 <= float(r["t"]) <= t1)

        for scenario in OrderedDict((r["scenario"], True) for r in by_parameter["scenario"]):
            # Of the recorded trials, the most crowded one that the planner brought to the goal (else the most
            # crowded one): a trial that crossed an empty scene shows nothing.
            recorded = sorted(t for s, t in scene_of if s == scenario) or [0]
            chosen = max(recorded, key=lambda t: (outcome_of.get((scenario, t)) == "goal", crowd((scenario, t)), -t))
            key = (scenario, chosen)
            scene, path, outcome = scene_of[key], path_of[key], outcome_of.get(key, "?")
            out = os.path.join(args.out, f"trajectory_{scenario}.png")
            plot_trajectory(scenario, chosen, outcome, scene, path, planner, out)
            written.append(out)
    for w in written:
        print(f"plot_results: wrote {w}")


if __name__ == "__main__":
    main()
