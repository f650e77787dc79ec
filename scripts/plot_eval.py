#!/usr/bin/env python3
"""Figures of one `stplan eval` run, from its CSVs:

  - summary.png: per planner (and scenario, or swept value), the success rate with its Wilson 95 % interval and the
    mean time cost with its 95 % interval, from summary_full.csv (an older folder with only summary.csv gets the
    bars without intervals);
  - trajectories.png: small multiples, a column per planner and a row per recorded trial (trials 0-2, whose true
    obstacles scenes.csv holds; the same trial number is the same situation for every planner). Each panel shows the
    workspace boundary, the start, the goal and its tolerance circle, the obstacles' tracks, the executed path
    coloured by the time since the trial's start on one scale shared by all panels, the robot and the nearby
    obstacles' safe-distance discs at a few instants, the closest approach, and the end of a failed trial marked by
    its outcome. A batch of several settings (a sweep folder) also gets trajectories_<value>.png per setting.

The scene's geometry (boundary, start, goal, safe distance) is not in the CSV files; plot_results.scene_geometry
derives it from batch.info and the scenarios' fixed rules.

Usage: /usr/bin/python3 scripts/plot_eval.py RESULTS_DIR
"""
import math
import os
import re
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_results import (SHORT, TIME_CMAP, Tracks, batch_info, check_safe_distance, closest_approach,  # noqa: E402
                          draw_end, draw_path, draw_scene, draw_trial, fit_legend, layout_above, legend_height,
                          matching_approach, path_arrays, read_csv, scene_box, scene_geometry, seconds,
                          setting_descriptions, shrink_text, tilt_crowded_ticks, trial_legend_handles,
                          with_settings, wrap_text)


PLURAL = {"goal": "goals", "collision": "collisions", "timeout": "timeouts", "planner_failure": "planner failures"}


def planner_colours(planners):
    """One colour per planner, in the order given (matplotlib's tab10 cycle)."""
    cycle = plt.get_cmap("tab10")
    return {p: cycle(i % 10) for i, p in enumerate(planners)}


def setting_of(row, parameter):
    """A summary, runs or trajectories row's setting: (swept value, scenario); the value is "" outside a sweep."""
    if "sweep_value" in row:
        value = row["sweep_value"]
    else:
        value = row.get(parameter, "") if parameter else ""
    return value, row["scenario"]


def setting_label(setting, parameter):
    value, scenario = setting
    if parameter and parameter != "scenario":
        return f"{parameter} = {value}"
    return SHORT.get(scenario, scenario)


def plot_summary(rows, info, out):
    """Success rate and mean time cost per planner, grouped by setting, with their 95 % intervals when the rows
    (summary_full.csv) have them; info is the folder's batch_info."""
    parameter = info.get("parameter", "")
    planners = list(OrderedDict((r["planner"], True) for r in rows))
    settings = list(OrderedDict((setting_of(r, parameter), True) for r in rows))
    colours = planner_colours(planners)
    full = "success_low" in rows[0]
    one = len(settings) == 1
    width = 0.8 / (1 if one else len(planners))
    n_bars = len(planners) * len(settings)
    fig, (a, b) = plt.subplots(1, 2, figsize=(min(16, max(8.5, 0.75 * n_bars + 4)), 4.4))
    count_texts = []
    for i, planner in enumerate(planners):
        by = {setting_of(r, parameter): r for r in rows if r["planner"] == planner}
        xs, rate, low, high, cost, half, counts = [], [], [], [], [], [], []
        for j, s in enumerate(settings):
            r = by.get(s)
            if r is None:
                continue
            xs.append(i if one else j + (i - (len(planners) - 1) / 2) * width)
            p = 100 * float(r["success_rate"])
            rate.append(p)
            low.append(p - 100 * float(r["success_low"]) if full else 0)
            high.append(100 * float(r["success_high"]) - p if full else 0)
            cost.append(float(r["mean_time_cost"]))
            half.append(float(r["time_cost_half_width"]) if full else 0)
            goals = r.get("goals") or str(round(float(r["success_rate"]) * int(r["trials"])))
            counts.append(f"{goals}/{r['trials']}")
        label = planner if one or not by else f"{planner} (n={next(iter(by.values()))['trials']})"
        kw = dict(capsize=3, error_kw=dict(elinewidth=1.0, ecolor="black")) if full else {}
        a.bar(xs, rate, width, yerr=[low, high] if full else None, color=colours[planner], label=label, **kw)
        b.bar(xs, cost, width, yerr=half if full else None, color=colours[planner], label=label, **kw)
        for x, p, h, text in zip(xs, rate, high, counts):
            count_texts.append(a.text(x, min(p + h, 100) + 1.5, text, ha="center", va="bottom", fontsize=7))
    max_time = {float(r["max_time"]) for r in rows}
    for t in sorted(max_time):
        b.axhline(t, color="0.4", linestyle="--", linewidth=0.8, zorder=0)
    b.text(0.99, max(max_time), f"max_time {seconds(rows, 'max_time')}", transform=b.get_yaxis_transform(),
           ha="right", va="bottom", fontsize=7, color="0.3")
    if one:
        ticks, labels = range(len(planners)), planners
    else:
        ticks, labels = range(len(settings)), [setting_label(s, parameter) for s in settings]
    interval = " (Wilson 95 % interval)" if full else ""
    a.set_ylabel("success rate (%)")
    a.set_ylim(0, 112)
    a.set_yticks(range(0, 101, 20))
    a.set_title("success rate" + interval + "; goals/trials", fontsize=10.5)
    b.set_ylabel(f"mean time cost (s; a failure counts {seconds(rows, 'max_time')})")
    tops = [float(r["mean_time_cost"]) + (float(r["time_cost_half_width"]) if full else 0) for r in rows]
    b.set_ylim(0, max(tops + [max(max_time)]) * 1.08)
    b.set_title("mean time cost" + (" (95 % interval)" if full else ""), fontsize=10.5)
    for ax in (a, b):
        ax.set_xticks(list(ticks))
        ax.set_xticklabels(labels, fontsize=8 if len(labels) > 6 else 9)
        ax.grid(axis="y", alpha=0.3)
        ax.set_axisbelow(True)
    trials = sorted({r["trials"] for r in rows}, key=int)
    where = setting_label(settings[0], parameter) if one else ", ".join(
        OrderedDict((SHORT.get(s[1], s[1]), True) for s in settings))
    oracle = ", ground-truth future (oracle)" if info.get("oracle") == "true" else ""
    title = fig.suptitle(f"{where}: closed-loop evaluation{oracle}, {'/'.join(trials)} trials per planner",
                         fontsize=11)
    wrap_text(fig, title, fig.get_figwidth() - 0.3)
    # The planners' legend (for groups of bars) below the panels, in as many rows as it needs.
    legend = None if one else fit_legend(fig, *a.get_legend_handles_labels(), frameon=False)
    layout_above(fig, legend)
    if tilt_crowded_ticks(fig, (a, b)):
        layout_above(fig, legend)
    upright_counts(fig, a, count_texts, 1.0 if one else width)
    fig.savefig(out, dpi=120)
    plt.close(fig)


def upright_counts(fig, ax, texts, spacing):
    """Turns the goals/trials labels above the bars upright when one is wider than the bars' spacing (data units)
    and they would run into each other (many planners), and raises the axis' top to hold them."""
    renderer = fig.canvas.get_renderer()
    room = abs(ax.transData.transform((spacing, 0))[0] - ax.transData.transform((0, 0))[0])
    if not texts or max(t.get_window_extent(renderer).width for t in texts) < 0.9 * room:
        return
    for t in texts:
        t.set_rotation(90)
    # Even upright thicker than the bars' spacing: a smaller font, down to 5 pt.
    while max(t.get_window_extent(renderer).width for t in texts) > 0.9 * room and texts[0].get_fontsize() > 5:
        for t in texts:
            t.set_fontsize(max(5.0, 0.9 * t.get_fontsize()))
    low, high = ax.get_ylim()
    # The tallest label, and 3 px, above its bar's top (at most 100 + 1.5), in the axis' height.
    share = (max(t.get_window_extent(renderer).height for t in texts) + 3) / ax.bbox.height
    if share < 0.5:
        ax.set_ylim(low, max(high, (101.5 - low * share) / (1 - share)))


def outcome_text(run, path):
    """A panel's second title line: how the trial ended, and its minimum clearance."""
    if run is None:
        return ""
    outcome = run["outcome"]
    end = path[0][-1] - path[0][0] if len(path[0]) else 0.0
    clearance = float(run["min_clearance"])
    clear = f", min clear. {clearance:.2f} m" if math.isfinite(clearance) else ", no obstacle met"
    if outcome == "goal":
        return f"goal in {float(run['time_cost']):.1f} s" + clear
    if outcome == "timeout":
        return f"timeout after {end:.1f} s" + clear
    return f"{outcome.replace('_', ' ')} at {end:.1f} s" + clear


def setting_records(info, setting, paths, scenes, runs):
    """One setting's rows (value, scenario): the executed paths per (planner, trial), the recorded obstacles per
    trial and the runs.csv row per (planner, trial); and its planners, in batch.info's order."""
    parameter = info.get("parameter", "")
    path_of, scene_of, run_of = defaultdict(list), defaultdict(list), {}
    for r in paths:
        if setting_of(r, parameter) == setting:
            path_of[(r["planner"], int(r["trial"]))].append(r)
    for r in scenes:
        if setting_of(r, parameter) == setting:
            scene_of[int(r["trial"])].append(r)
    for r in runs:
        if setting_of(r, parameter) == setting:
            run_of[(r["planner"], int(r["trial"]))] = r
    listed = [p for p in info.get("batch.planners", "").split(",") if p]
    planners = [p for p in listed if any(k[0] == p for k in path_of)]
    planners += [p for p in OrderedDict((k[0], True) for k in path_of) if p not in planners]
    return path_of, scene_of, run_of, planners


def small_multiples(rows, cols, aspect, handles, title):
    """The figure of plot_trajectories, laid out in inches: rows x cols panels (shared axes) of the scene's aspect
    (height / width) with room for two title lines above each, the time colour bar's axes at the right, the legend
    of the handles below in as many rows as it needs (fit_legend), and the title above, wrapped to the figure's
    width. Returns the figure, the panels, the colour bar's axes and the width (in) a panel's title may take."""
    panel, wgap, hgap, left, right = 2.9, 0.22, 0.62, 0.55, 1.1
    width = left + cols * panel + (cols - 1) * wgap + right
    if width < 7.5:  # room for the legend and the title: centre the panels
        left, right, width = left + (7.5 - width) / 2, right + (7.5 - width) / 2, 7.5
    fig = plt.figure(figsize=(width, 4.0))  # its height once the legend and the title are measured
    legend = fit_legend(fig, handles, width=width - 0.2, frameon=False)
    heading = fig.suptitle(title, fontsize=10.5, va="top")
    wrap_text(fig, heading, width - 0.3)
    # 0.12 in above the title and 0.62 in under it for the panels' titles; the last row's x labels above the legend.
    top = 0.74 + heading.get_window_extent(fig.canvas.get_renderer()).height / fig.dpi
    bottom = legend_height(fig, legend) + 0.52
    height = top + rows * panel * aspect + (rows - 1) * hgap + bottom
    fig.set_size_inches(width, height)
    heading.set_y(1 - 0.12 / height)
    axes = fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False)
    fig.subplots_adjust(left=left / width, right=1 - right / width, top=1 - top / height, bottom=bottom / height,
                        wspace=wgap / panel, hspace=hgap / (panel * aspect))
    cax = fig.add_axes([1 - (right - 0.15) / width, bottom / height, 0.14 / width, 1 - (top + bottom) / height])
    return fig, axes, cax, panel + wgap - 0.1


def fit_upright(fig, text, height):
    """Wraps a vertical Text (a colour bar's label), then scales its font down, to at most `height` inches."""
    rotation = text.get_rotation()
    text.set_rotation(0)
    wrap_text(fig, text, height)
    shrink_text(fig, text, height)
    text.set_rotation(rotation)


def draw_overview(axes, planners, every, run_of, arrays, geometry, norm):
    """The last row: per planner (a panel of axes each), every trial's executed path and how it ended."""
    for ax, planner in zip(axes, planners):
        draw_scene(ax, geometry)
        counts = OrderedDict()
        for trial in every:
            run = run_of.get((planner, trial))
            outcome = run["outcome"] if run else "?"
            counts[outcome] = counts.get(outcome, 0) + 1
            path = arrays.get((planner, trial), path_arrays([]))
            draw_path(ax, path, norm, linewidth=1.0, alpha=0.8)
            draw_end(ax, path, outcome, scale=0.75)
        ax.set_title(f"{planner}, all {len(every)} trials (obstacles not recorded)\n"
                     + ", ".join(f"{n} {PLURAL.get(o, o) if n > 1 else o.replace('_', ' ')}"
                                 for o, n in counts.items()), fontsize=8.5)


def plot_trajectories(info, setting, paths, scenes, runs, outs, max_trials=3):
    """The small multiples of one setting (value, scenario): a column per planner, a row per recorded trial, saved
    as every file of outs. False when the setting has no executed path."""
    parameter = info.get("parameter", "")
    value, scenario = setting
    path_of, scene_of, run_of, planners = setting_records(info, setting, paths, scenes, runs)
    trials = sorted(scene_of)[:max_trials] or sorted({k[1] for k in path_of})[:max_trials]
    if not planners or not trials:
        return False
    arrays = {k: path_arrays(v) for k, v in path_of.items()}
    tracks = {t: Tracks(scene_of[t]) for t in trials}
    approach = {(p, t): closest_approach(arrays[(p, t)], tracks[t]) if (p, t) in arrays else None
                for p in planners for t in trials}
    geometry = check_safe_distance(
        scene_geometry(info, scenario, value),
        [(float(run_of[k]["min_clearance"]), a) for k, a in approach.items() if k in run_of],
        f"plot_eval: {setting_label(setting, parameter)}")
    # The closest approach of each panel, where it matches runs.csv's min_clearance.
    near = {k: matching_approach(a, geometry, float(run_of[k]["min_clearance"]) if k in run_of else None)
            for k, a in approach.items()}
    # A last row with every trial's path when there are more than the recorded ones (their obstacles are not
    # recorded), so that every failure shows.
    every = sorted({k[1] for k in arrays})
    overview = len(every) > len(trials)
    drawn = [k for k in arrays if k[0] in planners and (overview or k[1] in trials) and len(arrays[k][0])]
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=max([1e-6] + [arrays[k][0][-1] - arrays[k][0][0]
                                                                     for k in drawn]))
    outcomes = {run_of[(p, t)]["outcome"] if (p, t) in run_of else "?"
                for p in planners for t in set(trials) | set(every if overview else [])}
    handles = trial_legend_handles(geometry, outcomes, approach=any(a is not None for a in near.values()),
                                   obstacles=any(len(tr) for tr in tracks.values()))
    c_s = geometry["safe_distance"]
    scene = setting_label(setting, parameter) if parameter and parameter != "scenario" else scenario
    oracle = ", ground-truth future (oracle)" if info.get("oracle") == "true" else ""
    title = (f"{scene}: executed robot paths, trials {', '.join(map(str, trials))}"
             + (f" with their obstacles, and all {len(every)}" if overview else "") + oracle
             + (f"\nsafe distance C_s = {c_s:g} m ({geometry['safe_distance_note']}), goal tolerance "
                f"{geometry['goal_tolerance']:g} m" if c_s is not None else ""))
    # One box for every panel (the workspace's, or all the paths'): panels of its aspect (square for the squares and
    # circles).
    box = scene_box(geometry, tuple(np.concatenate(a) for a in zip(*(arrays[k] for k in drawn))) if drawn else None)
    aspect = min(2.5, max(0.3, (box[3] - box[2]) / (box[1] - box[0]))) if box else 1.0
    fig, axes, cax, title_room = small_multiples(len(trials) + overview, len(planners), aspect, handles, title)
    for i, trial in enumerate(trials):
        for j, planner in enumerate(planners):
            ax, key = axes[i][j], (planner, trial)
            path, run = arrays.get(key, path_arrays([])), run_of.get(key)
            step = draw_trial(ax, geometry, path, tracks[trial], run["outcome"] if run else "?", norm,
                              approach=near[key])
            ax.set_title(f"{planner}, trial {trial}\n{outcome_text(run, path)}", fontsize=8.5)
            if step is not None:
                # In the corner, under the workspace's boundary (for its default margin) and behind what is drawn.
                ax.text(0.02, 0.006, f"dots every {step:g} s", transform=ax.transAxes, fontsize=6.5, color="0.3",
                        va="bottom", zorder=0.5)
    if overview:
        draw_overview(axes[-1], planners, every, run_of, arrays, geometry, norm)
    for i, row in enumerate(axes):
        for j, ax in enumerate(row):
            if box is not None:
                ax.set_xlim(box[0], box[1])
                ax.set_ylim(box[2], box[3])
            ax.set_aspect("equal")
            ax.tick_params(labelsize=7.5)
            if i == len(axes) - 1:
                ax.set_xlabel("x (m)", fontsize=8.5)
            if j == 0:
                ax.set_ylabel("y (m)", fontsize=8.5)
            shrink_text(fig, ax.title, title_room)  # a long planner name or outcome: not into the next title
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=TIME_CMAP), cax=cax,
                       label="time since the trial's start (s)")
    fit_upright(fig, bar.ax.yaxis.label, cax.get_position().height * fig.get_figheight())  # a single low row
    for out in outs:
        fig.savefig(out, dpi=110)
    plt.close(fig)
    return True


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_eval.py RESULTS_DIR")
    directory = sys.argv[1]
    info = batch_info(directory)
    parameter = info.get("parameter", "")
    full = os.path.join(directory, "summary_full.csv")
    summary = full if os.path.exists(full) else os.path.join(directory, "summary.csv")
    rows = with_settings(read_csv(summary), info)
    written = [os.path.join(directory, "summary.png")]
    plot_summary(rows, info, written[0])
    trajectories = os.path.join(directory, "trajectories.csv")
    if os.path.exists(trajectories):
        paths = read_csv(trajectories)
        scenes_file = os.path.join(directory, "scenes.csv")
        scenes = read_csv(scenes_file) if os.path.exists(scenes_file) else []
        runs = read_csv(os.path.join(directory, "runs.csv"))
        settings = list(OrderedDict((setting_of(r, parameter), True) for r in paths))
        if not settings:
            settings = [(v, s) for v, s, _ in setting_descriptions(info)]
        for k, setting in enumerate(settings):
            names = ["trajectories.png"] if k == 0 else []
            if len(settings) > 1:
                names.append("trajectories_" + re.sub(r"[^A-Za-z0-9_.+-]", "_", setting[0] or setting[1]) + ".png")
            outs = [os.path.join(directory, name) for name in names]
            if plot_trajectories(info, setting, paths, scenes, runs, outs):
                written.extend(outs)
    print("plot_eval: wrote " + ", ".join(written))


if __name__ == "__main__":
    main()
