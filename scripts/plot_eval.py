#!/usr/bin/env python3
"""Figures of one `stplan eval` run, from its CSVs: success rate and time cost per planner (summary.png) and the
executed robot paths of the first trials among the pedestrians' positions (trajectories.png).

Usage: /usr/bin/python3 scripts/plot_eval.py RESULTS_DIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_results import batch_info, seconds, with_settings  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_summary(rows, out):
    labels = [f"{r['planner']}\n{r['scenario']}" for r in rows]
    success = [100.0 * float(r["success_rate"]) for r in rows]
    cost = [float(r["mean_time_cost"]) for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(max(6, 1.6 * len(rows) + 3), 3.8))
    a.bar(labels, success, color="tab:blue")
    a.set_ylabel("success rate (%)")
    a.set_ylim(0, 100)
    a.set_title("success rate")
    b.bar(labels, cost, color="tab:orange")
    b.set_ylabel(f"mean time cost (s; failures count {seconds(rows, 'max_time')})")
    b.set_title("time cost")
    for ax in (a, b):
        ax.tick_params(axis="x", labelsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def plot_trajectories(rows, out, max_trials=6):
    fig, ax = plt.subplots(figsize=(6, 5))
    keys = []
    for r in rows:
        key = (r["planner"], r["trial"])
        if key not in keys:
            keys.append(key)
    keys = keys[:max_trials]
    cmap = plt.get_cmap("viridis")
    for planner, trial in keys:
        pts = [r for r in rows if r["planner"] == planner and r["trial"] == trial]
        xs = [float(r["x"]) for r in pts]
        ys = [float(r["y"]) for r in pts]
        ts = [float(r["t"]) - float(pts[0]["t"]) for r in pts]
        ax.plot(xs, ys, color="0.7", linewidth=0.8, zorder=1)
        sc = ax.scatter(xs, ys, c=ts, cmap=cmap, s=6, zorder=2)
        ax.annotate(f"{planner} #{trial}", (xs[-1], ys[-1]), fontsize=7)
    if keys:
        fig.colorbar(sc, ax=ax, label="time since trial start (s)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.set_title("executed robot paths")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_eval.py RESULTS_DIR")
    directory = sys.argv[1]
    rows = with_settings(read(os.path.join(directory, "summary.csv")), batch_info(directory))
    plot_summary(rows, os.path.join(directory, "summary.png"))
    trajectories = os.path.join(directory, "trajectories.csv")
    if os.path.exists(trajectories):
        plot_trajectories(read(trajectories), os.path.join(directory, "trajectories.png"))
    print(f"plot_eval: wrote {directory}/summary.png and {directory}/trajectories.png")


if __name__ == "__main__":
    main()
