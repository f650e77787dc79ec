#!/usr/bin/env python3
"""An animated GIF of one closed-loop trial of a `stplan eval` (or `sweep`) folder: the true obstacles as discs of
their safe distance C_s (red while the robot touches or is inside one) with their last 0.6 s as a trail, the robot
(a point: C_s is the centre-to-centre distance, so the discs are what its centre must stay out of), its executed
path so far, the time and the current clearance, in the workspace with the start, the goal and its tolerance
circle.

Only trials 0-2 have their obstacles recorded (scenes.csv) and their plans (plans.csv: a row per waypoint of the
plan made at plan_t, with used = 1 when the robot executed it); another trial is drawn without them. The robot's
current plan is the last executed one made at or before the frame's time.

Usage: /usr/bin/python3 scripts/animate_trial.py RESULTS_DIR --planner P --trial K [--out FILE.gif] [--fps N]
           [--setting VALUE] [--max-frames N]
"""
import argparse
import math
import os
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Patch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_eval import setting_of  # noqa: E402
from plot_results import (SHORT, Tracks, batch_info, check_safe_distance, closest_approach,  # noqa: E402
                          draw_scene, path_arrays, read_csv, robot_at, scene_box, scene_geometry, scene_limits,
                          shrink_text)

TRAIL = 0.6  # s of each obstacle's past drawn behind it
DISC = "tab:blue"
HIT = "red"
CONTACT = 1e-3  # m: a disc the robot is this close to its border, or inside, is drawn red


def trails(tracks, now):
    """The last TRAIL s of each obstacle present at `now` (x, y arrays ending at its position then), within the
    continuous piece of its track it is on (not across a gap or a jump)."""
    for t, x, y, joined in tracks.tracks.values():
        i = int(np.searchsorted(t, now, side="right")) - 1
        if i < 0 or (t[i] < now - 1e-9 and (i == len(t) - 1 or not joined[i])):
            continue
        j = i
        while j > 0 and joined[j - 1] and t[j - 1] >= now - TRAIL - 1e-9:
            j -= 1
        px, py = list(x[j:i + 1]), list(y[j:i + 1])
        if t[i] < now - 1e-9:
            w = (now - t[i]) / (t[i + 1] - t[i])
            px.append(x[i] + w * (x[i + 1] - x[i]))
            py.append(y[i] + w * (y[i + 1] - y[i]))
        if len(px) > 1:
            yield px, py


def frame_times(t0, t1, max_frames, period=0.1):
    """The instants of the frames: every `period` s (a multiple of it when the trial is long), then the end."""
    step = period * max(1, math.ceil((t1 - t0) / period / max(1, max_frames - 1)))
    times = list(np.arange(t0, t1 - 1e-9, step))
    return times + [t1], step


def load_plans(directory, setting, parameter, planner, trial):
    """The executed plans of every cycle from plans.csv, if the folder has one: a list of (plan_t, t, x, y arrays)
    (a plan that came late under the realtime option, used = 0, was not executed and is left out)."""
    path = os.path.join(directory, "plans.csv")
    if not os.path.exists(path):
        return None
    by_cycle = defaultdict(list)
    for r in read_csv(path):
        if (r["planner"] == planner and int(r["trial"]) == trial and setting_of(r, parameter) == setting
                and r.get("used", "1") == "1"):
            by_cycle[float(r["plan_t"])].append((float(r["t"]), float(r["x"]), float(r["y"])))
    return [(plan_t, *np.array(sorted(v)).T) for plan_t, v in sorted(by_cycle.items())]


def load_trial(directory, planner, trial, setting_value=None):
    """One trial of a result folder: (batch info, setting (value, scenario), executed path, recorded obstacles
    (Tracks), scene geometry with C_s checked against the data, executed plans or None, outcome). Exits when the
    folder has no executed path of the planner's trial (at the setting whose value is setting_value, if given)."""
    info = batch_info(directory)
    parameter = info.get("parameter", "")
    paths = [r for r in read_csv(os.path.join(directory, "trajectories.csv"))
             if r["planner"] == planner and int(r["trial"]) == trial]
    settings = list(OrderedDict((setting_of(r, parameter), True) for r in paths))
    if setting_value is not None:
        settings = [s for s in settings if setting_value in s]
    if not settings:
        sys.exit(f"animate_trial: {directory}: no executed path of planner {planner}, trial {trial}"
                 + (f", setting {setting_value}" if setting_value is not None else ""))
    setting = settings[0]
    value, scenario = setting
    path = path_arrays([r for r in paths if setting_of(r, parameter) == setting])
    scenes_file = os.path.join(directory, "scenes.csv")
    scenes = [r for r in read_csv(scenes_file) if setting_of(r, parameter) == setting] if os.path.exists(
        scenes_file) else []
    runs = {(r["planner"], int(r["trial"])): r for r in read_csv(os.path.join(directory, "runs.csv"))
            if setting_of(r, parameter) == setting}
    run = runs.get((planner, trial))
    outcome = run["outcome"] if run else "?"

    by_trial = defaultdict(list)
    for r in scenes:
        by_trial[int(r["trial"])].append(r)
    tracks = Tracks(by_trial.get(trial, []))
    if not len(tracks):
        print(f"animate_trial: trial {trial} has no recorded obstacles (scenes.csv holds trials "
              f"{sorted(by_trial) or 'none'}); drawing the path alone", file=sys.stderr)
    # C_s checked against every recorded trial of every planner of this setting (check_safe_distance).
    all_paths = defaultdict(list)
    for r in read_csv(os.path.join(directory, "trajectories.csv")):
        if setting_of(r, parameter) == setting and int(r["trial"]) in by_trial:
            all_paths[(r["planner"], int(r["trial"]))].append(r)
    geometry = check_safe_distance(
        scene_geometry(info, scenario, value),
        [(float(runs[k]["min_clearance"]), closest_approach(path_arrays(v), Tracks(by_trial[k[1]])))
         for k, v in all_paths.items() if k in runs], "animate_trial")
    plans = load_plans(directory, setting, parameter, planner, trial)
    if plans is None:
        print("animate_trial: the folder has no plans.csv (written by stplan since plans.csv was added); "
              "drawing the executed path only", file=sys.stderr)
    return info, setting, path, tracks, geometry, plans, outcome


def legend_handles(tracks, c_s, plans, geometry):
    """The legend's entries: the robot, its path, the obstacles and their trails (when recorded), the current plan
    (when plans.csv has some) and the goal."""
    handles = [Line2D([], [], marker="o", color="black", markeredgecolor="white", linestyle="none", markersize=7,
                      label="robot (a point)"),
               Line2D([], [], color="crimson", linewidth=1.8, label="executed path")]
    if len(tracks):
        handles.append(Patch(facecolor=DISC, alpha=0.3, edgecolor=DISC, label=f"obstacle, safe distance "
                                                                              f"C_s = {c_s:g} m"))
        handles.append(Line2D([], [], color="0.55", linewidth=1.0, label=f"obstacle's last {TRAIL:g} s"))
    if plans:
        handles.append(Line2D([], [], color="black", linestyle="--", linewidth=1.0, label="current plan"))
    if geometry["goal"] is not None:
        handles.append(Line2D([], [], marker="*", color="white", markeredgecolor="black", linestyle="none",
                              markersize=11, label=f"goal ({geometry['goal_tolerance']:g} m tolerance)"))
    return handles


def trial_figure(info, setting, path, geometry, handles, what):
    """The animation's figure, laid out in inches: the axes 4.7 in wide, of the scene's aspect, with the workspace
    (draw_scene); the title (the setting, then `what`: the planner, the trial and its outcome) and room for the
    clock above, the x label and the legend below. Returns (fig, ax)."""
    parameter = info.get("parameter", "")
    value, scenario = setting
    box = scene_box(geometry, path)
    aspect = min(1.6, max(0.3, (box[3] - box[2]) / (box[1] - box[0]))) if box else 1.0
    left, right, top, bottom = 0.7, 0.2, 0.65, 0.5 + 0.2 * math.ceil(len(handles) / 2)
    width = 5.6
    height = top + (width - left - right) * aspect + bottom
    fig, ax = plt.subplots(figsize=(width, height))
    fig.subplots_adjust(left=left / width, right=1 - right / width, top=1 - top / height, bottom=bottom / height)
    draw_scene(ax, geometry, path)
    scene_limits(ax, geometry, path)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.2)
    where = scenario + (f", {parameter} = {value}" if parameter and parameter != "scenario" else "")
    title = ax.set_title(f"{SHORT.get(scenario, scenario) if len(where) > 40 else where}: {what}", fontsize=11,
                         pad=20)
    # Centred over the axes: a long planner name is set smaller rather than cut at the figure's edge.
    shrink_text(fig, title, width - left - right + 2 * min(left, right) - 0.1)
    fig.legend(handles=handles, fontsize=8, loc="lower center", ncol=2, frameon=False)
    return fig, ax


MAX_FPS = 60.0
DPI_RANGE = (10, 300)
MAX_FRAMES = 3000


def check_frame_options(parser, args):
    """What a GIF may cost is bounded: frames (--max-frames, and --fps for the held last frame) and pixels (--dpi).
    Out of range is one line naming the option and exit 2 (argparse's error)."""
    if not (0.0 < args.fps <= MAX_FPS):
        parser.error(f"--fps must be in (0, {MAX_FPS:g}], got {args.fps:g}")
    if not (DPI_RANGE[0] <= args.dpi <= DPI_RANGE[1]):
        parser.error(f"--dpi must be in [{DPI_RANGE[0]}, {DPI_RANGE[1]}], got {args.dpi}")
    if not (1 <= args.max_frames <= MAX_FRAMES):
        parser.error(f"--max-frames must be in [1, {MAX_FRAMES}], got {args.max_frames}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="an stplan eval or sweep --out folder")
    parser.add_argument("--planner", required=True, help="the planner whose trial to animate")
    parser.add_argument("--trial", type=int, required=True, help="the trial number (0-2 have recorded obstacles)")
    parser.add_argument("--out", help="the GIF to write (default RESULTS_DIR/trial_PLANNER_K.gif)")
    parser.add_argument("--fps", type=float, default=10.0, help="frames per second (default 10: real time at 0.1 s "
                                                                "a frame)")
    parser.add_argument("--setting", help="in a sweep folder: the swept value (default the first)")
    parser.add_argument("--max-frames", type=int, default=120, help="at most this many frames (default 120; a "
                                                                    "longer trial skips instants)")
    parser.add_argument("--dpi", type=int, default=82, help="resolution of the 5.6 in wide frames (default 82)")
    args = parser.parse_args()
    check_frame_options(parser, args)
    trial = load_trial(args.results, args.planner, args.trial, args.setting)
    info, setting, path, tracks, geometry, plans, outcome = trial
    c_s = geometry["safe_distance"] or 0.0
    t, x, y = path
    t0, t1 = t[0], t[-1]
    times, step = frame_times(t0, t1, args.max_frames)
    hold = int(round(args.fps))  # the last frame is shown for a second
    frames = list(range(len(times))) + [len(times) - 1] * hold

    fig, ax = trial_figure(info, setting, path, geometry, legend_handles(tracks, c_s, plans, geometry),
                           f"{args.planner}{' (oracle)' if info.get('oracle') == 'true' else ''}, trial {args.trial} "
                           f"({outcome})")
    (trace,) = ax.plot([], [], color="crimson", linewidth=1.8, zorder=6)
    (robot,) = ax.plot([], [], marker="o", color="black", markeredgecolor="white", markersize=7, zorder=10)
    (plan_line,) = ax.plot([], [], color="black", linestyle="--", linewidth=1.0, marker=".", markersize=3, zorder=7)
    clock = ax.text(0.5, 1.012, "", transform=ax.transAxes, ha="center", va="bottom", fontsize=10,
                    family="monospace")
    dynamic = []

    def draw(frame):
        for artist in dynamic:
            artist.remove()
        dynamic.clear()
        now = times[frame]
        rx, ry = robot_at(path, [now])
        done = t <= now + 1e-9
        trace.set_data(np.append(x[done], rx), np.append(y[done], ry))
        robot.set_data(rx, ry)
        nearest = math.inf
        for _, (ox, oy, present) in tracks.positions([now]).items():
            if not present[0]:
                continue
            distance = math.hypot(ox[0] - rx[0], oy[0] - ry[0])
            nearest = min(nearest, distance)
            colour = HIT if distance <= c_s + CONTACT else DISC
            dynamic.append(ax.add_patch(Circle((ox[0], oy[0]), c_s, facecolor=colour, alpha=0.3, edgecolor="none",
                                               zorder=3)))
            dynamic.append(ax.add_patch(Circle((ox[0], oy[0]), c_s, fill=False, edgecolor=colour, linewidth=0.9,
                                               zorder=4)))
        for px, py in trails(tracks, now):
            dynamic.extend(ax.plot(px, py, color="0.55", linewidth=1.0, zorder=2))
        if plans:
            current = [p for p in plans if p[0] <= now + 1e-9]
            if current:
                plan_line.set_data(current[-1][2], current[-1][3])
        text = f"t = {now - t0:4.1f} s"
        if math.isfinite(nearest):
            text += f"   clearance {nearest - c_s:5.2f} m"
        if frame == len(times) - 1 and outcome != "?":
            text += f"   {outcome.replace('_', ' ')}"
        clock.set_text(text)
        clock.set_color(HIT if frame == len(times) - 1 and outcome != "goal" else "black")
        return [trace, robot, clock]

    out = args.out or os.path.join(args.results, f"trial_{args.planner}_{args.trial}.gif")
    animation = FuncAnimation(fig, draw, frames=frames, blit=False)
    animation.save(out, writer=PillowWriter(fps=args.fps), dpi=args.dpi)
    plt.close(fig)
    size = os.path.getsize(out)
    print(f"animate_trial: wrote {out} ({len(frames)} frames, every {step:g} s of the trial, {size / 1e6:.2f} MB)")


if __name__ == "__main__":
    main()
