#!/usr/bin/env python3
"""Figures of the paper's experiments, regenerated from the CSVs that `stplan sweep` writes.

  - sweep_<param>.png, the layout of the paper's Fig. 4: success rate (Wilson 95 % bars) and mean time cost
    (95 % bars) against the swept parameter, one line per planner;
  - sequences.png, the layout of Fig. 5: success rate and time cost per ETH/UCY sequence, one bar per planner;
  - trajectory_<sequence>.png, like Fig. 6: the pedestrians' tracks and the robot's executed path during one trial
    (of trials 0-2, the most crowded one that reached the goal), time as colour, with the boundary circle, the start,
    the goal and its tolerance circle, the pedestrians' safe-distance discs at a few instants (and at the failure
    instant), and the closest approach.

The scene's geometry (boundary, start, goal, safe distance C_s) is not in the CSV files: it comes from batch.info
(goal_tolerance, the setting's description) and the scenario catalogue's fixed rules (scene_geometry).

Usage: /usr/bin/python3 scripts/plot_results.py --out FIGURE_DIR RESULT_DIR [RESULT_DIR ...]
Each RESULT_DIR is the --out folder of one `stplan sweep` (or `stplan eval`); folders that swept the same parameter
are combined (for example one with the deterministic planners at 100 trials and one with the sampling planners at
30). A sweep over `scenario` gives the per-sequence figures.
"""
import argparse
import csv
import math
import os
import re
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Patch, Rectangle  # noqa: E402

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


def feasible_rates(rows, point):
    """{point value: the ceiling's feasible rate in %} from the summary rows that carry one (a batch run with
    --set ceiling=true); point(r) is a row's sweep point."""
    rates = {}
    for r in rows:
        value = r.get("feasible_rate", "")
        if value not in ("", None, "nan"):
            rates.setdefault(point(r), 100 * float(value))
    return rates


# Text that fits: figure-wide legends below the panels in as many columns as fit the figure's width (measured at the
# legend's font, so that a legend of any number of entries wraps into rows instead of running past the figure's
# edges), the panels laid out above them, tick labels tilted when they would run into each other, and titles
# wrapped or scaled down to the room they have.
LEGEND_GAP = 0.08  # in between a figure legend and the panels' labels above it


def fit_legend(fig, handles, labels=None, width=None, **kwargs):
    """A legend of fig at its bottom centre in the fewest rows whose width fits `width` inches (the figure's less
    0.1 in by default), its entries spread evenly over the rows (11 entries in 3 rows: columns of 3, 3, 3, 2);
    kwargs go to fig.legend (fontsize 8 unless given). Returns the legend."""
    labels = [h.get_label() for h in handles] if labels is None else labels
    kwargs = dict(dict(fontsize=8, loc="lower center"), **kwargs)
    renderer = fig.canvas.get_renderer()
    room = (width if width is not None else fig.get_figwidth() - 0.1) * fig.dpi
    for rows in range(1, len(handles) + 1):
        ncol = math.ceil(len(handles) / rows)
        if math.ceil(len(handles) / ncol) < rows:
            continue  # the same columns as fewer rows gave
        legend = fig.legend(handles, labels, ncol=ncol, **kwargs)
        if ncol == 1 or legend.get_window_extent(renderer).width <= room:
            return legend
        legend.remove()
    return fig.legend(handles, labels, **kwargs)  # no entries


def legend_height(fig, legend):
    """How far a figure legend at the bottom (fit_legend) reaches up from the figure's bottom edge, in inches; 0 for
    no legend."""
    return legend.get_window_extent(fig.canvas.get_renderer()).y1 / fig.dpi if legend is not None else 0.0


def layout_above(fig, legend=None, top=1.0):
    """tight_layout of the panels above the figure legend at the bottom (None: over the whole height) and below
    `top` (a fraction of the figure's height)."""
    bottom = (legend_height(fig, legend) + LEGEND_GAP) / fig.get_figheight() if legend is not None else 0.0
    fig.tight_layout(rect=(0, bottom, 1, top))


def legend_below(fig, handles, labels=None, top=1.0, **kwargs):
    """fit_legend at the bottom of fig, the panels laid out above it (layout_above) with their x tick labels tilted
    where they would run into each other (tilt_crowded_ticks). Returns the legend."""
    legend = fit_legend(fig, handles, labels, **kwargs)
    layout_above(fig, legend, top)
    if tilt_crowded_ticks(fig, fig.axes):
        layout_above(fig, legend, top)
    return legend


def tilt_crowded_ticks(fig, axes, angle=30):
    """Tilts the x tick labels of each of the axes whose neighbouring labels overlap or touch (long planner or
    scenario names), anchored at their right end under the tick. True when it tilted any (the layout is then to be
    done again)."""
    fig.draw_without_rendering()  # the labels where the last layout put them
    renderer = fig.canvas.get_renderer()
    tilted = False
    for ax in axes:
        labels = [t for t in ax.get_xticklabels() if t.get_visible() and t.get_text()]
        boxes = sorted((b for b in (t.get_window_extent(renderer) for t in labels)
                        if ax.bbox.x0 - 1 <= (b.x0 + b.x1) / 2 <= ax.bbox.x1 + 1), key=lambda b: b.x0)
        if any(b.x0 < a.x1 + 2 for a, b in zip(boxes, boxes[1:])):
            for t in labels:
                t.set(rotation=angle, ha="right", rotation_mode="anchor")
            tilted = True
    return tilted


def wrap_text(fig, text, width):
    """Breaks a Text's lines at spaces where they are wider than `width` inches (a title listing many settings)."""
    renderer = fig.canvas.get_renderer()
    room = width * fig.dpi
    lines = []
    for line in text.get_text().split("\n"):
        current = ""
        for word in line.split(" "):
            text.set_text(f"{current} {word}" if current else word)
            if current and text.get_window_extent(renderer).width > room:
                lines.append(current)
                current = word
            else:
                current = text.get_text()
        lines.append(current)
    text.set_text("\n".join(lines))


def shrink_text(fig, text, width, smallest=6.0):
    """Scales a Text's font down (to `smallest` pt at least) so that it is at most `width` inches wide."""
    box = text.get_window_extent(fig.canvas.get_renderer())
    if box.width > width * fig.dpi:
        text.set_fontsize(max(smallest, text.get_fontsize() * width * fig.dpi / box.width))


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
    ceiling = feasible_rates(rows, lambda r: float(r[parameter]))
    if ceiling:
        xs = sorted(ceiling)
        a.plot(xs, [ceiling[x] for x in xs], "k--", linewidth=1.2, label="feasible (lower bound: a path was found)")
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
    fig.suptitle(f"simulation, sweep of {LABELS.get(parameter, parameter)}")
    legend_below(fig, handles, labels)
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
    ceiling = feasible_rates(rows, lambda r: r["scenario"])
    label = "feasible (lower bound: a path was found)"
    for j, s in enumerate(sequences):
        if s in ceiling:
            a.hlines(ceiling[s], j - 0.45, j + 0.45, colors="k", linestyles="--", linewidth=1.2, label=label)
            label = None  # one legend entry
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
    legend_below(fig, handles, labels)
    fig.savefig(out, dpi=120)
    plt.close(fig)


# The scene of a trial. The CSV files hold the executed path and the recorded obstacles, but not the workspace, the
# start, the goal or the safe distance: scene_geometry derives them from batch.info and the scenarios' fixed rules.

# The shipped sequences' boundary circles, (centre x, centre y, radius R) in m (scenarios/src/ScenarioCatalog.cpp,
# DESIGN.md Section 7.4), for a batch.info that does not describe its settings. The start is centre - (R, 0) and the
# goal centre + (R, 0).
SEQUENCE_CIRCLES = {
    "students001": (7.82, 6.88, 5.5),
    "students003": (7.73, 7.05, 7.1),
    "crowds_zara01": (7.59, 5.36, 7.2),
    "crowds_zara02": (7.50, 6.36, 7.3),
    "crowds_zara03": (7.53, 6.42, 7.4),
    "biwi_eth": (4.69, 4.83, 8.5),
    "biwi_hotel": (1.06, -2.83, 2.2),
}
# The scenarios' defaults (DESIGN.md Section 8.2): the simulation's square side and safe distance, and the safe
# distance of the sequences and dataset files, all in m.
SIM_SIZE = 10.0
SIM_SAFE_DISTANCE = 0.3
SEQUENCE_SAFE_DISTANCE = 0.4
NUMBER = r"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)"

# Recorded obstacle samples (scenes.csv, every 0.2 s) are joined by a straight line unless they are further apart in
# time than MAX_GAP s (the obstacle was out of the recorded box, or absent) or the obstacle would have moved faster
# than MAX_SPEED m/s (the simulation's re-entry at the antipodal point of the square, a jump).
MAX_GAP = 0.3
MAX_SPEED = 20.0
# Pedestrians within C_s + NEAR m of the robot get their safe-distance disc drawn at the snapshot instants.
NEAR = 1.0
TIME_CMAP = "viridis"
OUTCOME_STYLE = {
    # outcome: (marker, colour, size, label) of the end of a path
    "collision": ("X", "red", 11, "collision (contact point)"),
    "timeout": ("s", "darkorange", 8, "timeout (position at max_time)"),
    "planner_failure": ("D", "purple", 8, "planner failure (position then)"),
}


def setting_descriptions(info):
    """The batch's settings as batch.info lists them: (value, scenario, description) per setting, in order."""
    settings = []
    while f"batch.setting.{len(settings)}.scenario" in info:
        prefix = f"batch.setting.{len(settings)}"
        settings.append((info.get(prefix + ".value", ""), info[prefix + ".scenario"],
                         info.get(prefix + ".description", "")))
    return settings


def scene_geometry(info, scenario, value=""):
    """What the figures draw of a setting (a scenario, and its value of the swept parameter) of the batch whose
    batch.info is info, as a dict:

      - boundary: ("square", x0, y0, x1, y1), ("circle", cx, cy, R) or None (a YAML scenario: not recorded);
      - start, goal: (x, y) or None; goal_tolerance (m);
      - safe_distance: C_s (m) or None, and safe_distance_note, where it came from.

    The simulation's square [0, size]^2 has its size in the setting's description ("simulation 10x10 m, ..."), the
    start (0, size/2) and the goal (size, size/2); a sequence or dataset file has its boundary circle in the
    description ("boundary circle centre (cx, cy) radius R m"), the start centre - (R, 0) and the goal centre + (R,
    0) (DESIGN.md Sections 7.3-7.4). goal_tolerance and a swept safe_distance are in batch.info; otherwise C_s is the
    scenario's default, which an eval's `--set safe_distance=...` would have changed without a trace
    (check_safe_distance tests it against the data)."""
    parameter = info.get("parameter", "")
    settings = setting_descriptions(info)
    description = next((d for v, s, d in settings if s == scenario and v == value), None)
    if description is None:
        description = next((d for v, s, d in settings if s == scenario), "")

    def setting(key, default):
        return float(value) if parameter == key and value != "" else default

    geometry = {"boundary": None, "start": None, "goal": None,
                "goal_tolerance": setting("goal_tolerance", float(info.get("goal_tolerance", "0.3"))),
                "safe_distance": None, "safe_distance_note": "not recorded"}
    square = re.search(r"simulation " + NUMBER + "x", description)
    circle = re.search(r"boundary circle centre \(" + NUMBER + ", " + NUMBER + r"\) radius " + NUMBER + " m",
                       description)
    if square or (scenario == "sim" and not circle):
        size = float(square.group(1)) if square else setting("size", SIM_SIZE)
        geometry.update(boundary=("square", 0.0, 0.0, size, size), start=(0.0, size / 2), goal=(size, size / 2),
                        safe_distance=SIM_SAFE_DISTANCE, safe_distance_note="the simulation's default")
    elif circle or scenario in SEQUENCE_CIRCLES:
        cx, cy, radius = (float(g) for g in circle.groups()) if circle else SEQUENCE_CIRCLES[scenario]
        geometry.update(boundary=("circle", cx, cy, radius), start=(cx - radius, cy), goal=(cx + radius, cy),
                        safe_distance=SEQUENCE_SAFE_DISTANCE, safe_distance_note="the sequences' default")
    if parameter == "safe_distance" and value != "":
        geometry.update(safe_distance=float(value), safe_distance_note="the swept value")
    return geometry


def path_arrays(rows):
    """A trial's executed path (its trajectories.csv rows) as arrays t, x, y in time order."""
    samples = sorted((float(r["t"]), float(r["x"]), float(r["y"])) for r in rows)
    if not samples:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    t, x, y = np.array(samples).T
    return t, x, y


def robot_at(path, times):
    """The robot's positions at the times (arrays x, y): the executed path is straight between its waypoints."""
    t, x, y = path
    return np.interp(times, t, x), np.interp(times, t, y)


class Tracks:
    """The recorded true obstacles of one trial (its scenes.csv rows): per obstacle id, the samples in time order and
    which consecutive pairs may be joined (not across a gap in the recording or a jump: MAX_GAP, MAX_SPEED)."""

    def __init__(self, rows):
        by_id = defaultdict(list)
        for r in rows:
            by_id[r["id"]].append((float(r["t"]), float(r["x"]), float(r["y"])))
        self.tracks = {}
        for key, samples in by_id.items():
            t, x, y = np.array(sorted(samples)).T
            dt = np.diff(t)
            step = np.hypot(np.diff(x), np.diff(y))
            joined = (dt > 0) & (dt <= MAX_GAP) & (step <= MAX_SPEED * np.maximum(dt, 1e-12))
            self.tracks[key] = (t, x, y, joined)

    def __len__(self):
        return len(self.tracks)

    def pieces(self, t0=-math.inf, t1=math.inf):
        """The tracks' continuous pieces within [t0, t1], as (t, x, y) arrays of at least one sample."""
        for t, x, y, joined in self.tracks.values():
            keep = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
            if not keep.any():
                continue
            breaks = np.flatnonzero(~joined) + 1
            for part in np.split(np.arange(len(t)), breaks):
                part = part[keep[part]]
                if len(part):
                    yield t[part], x[part], y[part]

    def positions_each(self, times):
        """Yields, obstacle by obstacle (so that only one obstacle's arrays are held at a time), its id and its
        positions at the times: arrays x, y and present (False where it was not recorded then, or the instant falls
        inside a gap or a jump); obstacles recorded at none of the times are left out."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        for key, (t, x, y, joined) in self.tracks.items():
            i = np.clip(np.searchsorted(t, times, side="right") - 1, 0, len(t) - 1)
            present = np.abs(t[i] - times) <= 1e-9
            if len(t) > 1:
                k = np.minimum(i, len(t) - 2)
                present |= (times >= t[k]) & (times <= t[k + 1]) & joined[k]
            if present.any():
                yield key, (np.interp(times, t, x), np.interp(times, t, y), present)

    def positions(self, times):
        """Per obstacle id, its positions at the times, as positions_each gives them."""
        return dict(self.positions_each(times))

    def at(self, time):
        """The obstacles recorded at one instant: a list of (id, x, y)."""
        return [(key, x[0], y[0]) for key, (x, y, present) in self.positions([time]).items() if present[0]]


MAX_APPROACH_TIMES = 100000


def closest_approach(path, tracks, step=0.01):
    """The robot's closest approach to a recorded obstacle's centre along the executed path, sampled every step s
    (widened so that a long path has at most MAX_APPROACH_TIMES sample times) and at every waypoint: (time, robot
    (x, y), obstacle (x, y), distance), or None without a recorded obstacle."""
    t = path[0]
    if len(t) == 0 or not len(tracks):
        return None
    step = max(step, (t[-1] - t[0]) / MAX_APPROACH_TIMES)
    times = np.union1d(np.arange(t[0], t[-1], step), t)
    rx, ry = robot_at(path, times)
    best = None
    for _, (x, y, present) in tracks.positions_each(times):
        d = np.where(present, np.hypot(x - rx, y - ry), np.inf)
        i = int(np.argmin(d))
        if np.isfinite(d[i]) and (best is None or d[i] < best[3]):
            best = (times[i], (rx[i], ry[i]), (x[i], y[i]), d[i])
    return best


def matching_approach(approach, geometry, min_clearance):
    """The closest approach when it is where runs.csv's min_clearance was reached (within 1 cm), else None: an
    obstacle that appeared, or turned, between two of its 0.2 s samples may have come closer than the recorded
    samples show."""
    c_s = geometry["safe_distance"]
    if approach is None or c_s is None or min_clearance is None or not math.isfinite(min_clearance):
        return None
    return approach if abs(approach[3] - c_s - min_clearance) <= 0.01 else None


def check_safe_distance(geometry, trials, label):
    """Checks the geometry's C_s against the data and replaces it when the data disagree. For each trial (a pair
    min_clearance of runs.csv, closest_approach), the closest approach to a recorded obstacle's centre minus the
    recorded minimum clearance is C_s, up to the recording: obstacles are recorded every 0.2 s, so one that appeared
    between two samples, or turned, gives a larger (rarely a slightly smaller) value. C_s passes when it is within
    1 cm of at least half the trials' values; otherwise it becomes the median of the largest cluster of values (1 cm
    wide, the smallest of equal clusters). batch.info does not record an eval's `--set safe_distance`, so this is what
    reveals one."""
    estimates = sorted(approach[3] - clearance for clearance, approach in trials
                       if approach is not None and math.isfinite(clearance))
    c_s = geometry["safe_distance"]
    if not estimates or (c_s is not None and 2 * sum(abs(e - c_s) <= 0.01 for e in estimates) >= len(estimates)):
        return geometry
    clusters = [[e for e in estimates if 0 <= e - low <= 0.01] for low in estimates]
    estimate = float(np.median(max(clusters, key=len)))
    print(f"{label}: C_s = {c_s if c_s is not None else '(unknown)'} m ({geometry['safe_distance_note']}) does not "
          f"fit the data; using {estimate:.3f} m, inferred from {len(estimates)} trials' closest approaches and "
          "runs.csv's min_clearance", file=sys.stderr)
    return dict(geometry, safe_distance=round(estimate, 3), safe_distance_note="inferred from the data")


def draw_scene(ax, geometry, path=None):
    """The workspace boundary, the start (else the path's first point) and the goal with its tolerance circle."""
    boundary = geometry["boundary"]
    if boundary and boundary[0] == "square":
        x0, y0, x1, y1 = boundary[1:]
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="black", linewidth=1.2, zorder=1))
    elif boundary:
        ax.add_patch(Circle(boundary[1:3], boundary[3], fill=False, edgecolor="black", linewidth=1.2, zorder=1))
    start = geometry["start"]
    if start is None and path is not None and len(path[0]):
        start = (path[1][0], path[2][0])
    if start is not None:
        ax.plot(*start, marker="^", color="black", markersize=8, linestyle="none", zorder=8)
    goal = geometry["goal"]
    if goal is not None:
        ax.add_patch(Circle(goal, max(geometry["goal_tolerance"], 1e-3), fill=False, edgecolor="black",
                            linewidth=1.2, linestyle=":", zorder=8))
        ax.plot(*goal, marker="*", color="white", markersize=12, markeredgecolor="black", markeredgewidth=0.8,
                linestyle="none", zorder=8)


def scene_box(geometry, path=None, margin=None):
    """The box a trial's figure shows, (x0, x1, y0, y1): the workspace's box widened by margin (C_s + 0.2 m by
    default), else (a YAML scenario) the path's; None without either."""
    boundary = geometry["boundary"]
    if margin is None:
        margin = (geometry["safe_distance"] or 0.3) + 0.2
    if boundary and boundary[0] == "square":
        x0, y0, x1, y1 = boundary[1:]
    elif boundary:
        cx, cy, r = boundary[1:]
        x0, y0, x1, y1 = cx - r, cy - r, cx + r, cy + r
    elif path is not None and len(path[0]):
        x0, x1, y0, y1 = path[1].min(), path[1].max(), path[2].min(), path[2].max()
    else:
        return None
    return x0 - margin, x1 + margin, y0 - margin, y1 + margin


def scene_limits(ax, geometry, path=None, margin=None):
    """Equal-aspect limits: scene_box."""
    box = scene_box(geometry, path, margin)
    if box is not None:
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
    ax.set_aspect("equal")


def draw_discs(ax, centres, radius, colour, alpha=0.2, linewidth=0.8, zorder=3):
    """Safe-distance discs of radius C_s around obstacle centres: a faint fill and a solid edge of the colour."""
    for x, y in centres:
        ax.add_patch(Circle((x, y), radius, facecolor=colour, alpha=alpha, edgecolor="none", zorder=zorder))
        ax.add_patch(Circle((x, y), radius, fill=False, edgecolor=colour, linewidth=linewidth, zorder=zorder))


def snapshot_step(duration, most=8):
    """The interval (s) between the instants at which safe-distance discs are drawn: a round number giving at most
    `most` instants."""
    for step in (0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0):
        if duration / step <= most:
            return step
    return duration / most


def draw_trial(ax, geometry, path, tracks, outcome, norm, pedestrians="tracks", approach=None):
    """One trial: the scene (draw_scene), the recorded obstacles, the executed path coloured by the time since the
    trial's start (norm), at snapshot instants the robot's position and the safe-distance discs of the obstacles
    near it in the same colour, the closest approach (approach, from closest_approach) as a dashed disc and a
    segment, and the path's end of a failed trial marked by the outcome (OUTCOME_STYLE), with the discs of the
    obstacles near it then in the outcome's colour. pedestrians="tracks" draws the obstacles' tracks as faint lines
    (fainter in a long trial), "samples" as time-coloured squares (the paper's Fig. 6). Returns the snapshot step
    (s), or None."""
    cmap = plt.get_cmap(TIME_CMAP)
    t, x, y = path
    draw_scene(ax, geometry, path)
    if not len(t):
        return None
    t0, t1 = t[0], t[-1]
    # The tracks of a long trial fill the workspace: they fade with its length.
    faint = min(1.0, max(0.25, 8.0 / max(t1 - t0, 1e-9)))
    for pt, px, py in tracks.pieces(t0, t1):
        if pedestrians == "samples":
            ax.plot(px, py, color="0.8", linewidth=0.7, zorder=1)
            ax.scatter(px, py, c=pt - t0, cmap=cmap, norm=norm, s=4, marker="s", linewidths=0, zorder=2)
        else:
            ax.plot(px, py, color="0.78", linewidth=0.6, alpha=faint, zorder=1)
    radius = geometry["safe_distance"]
    step = None
    if radius is not None and len(tracks):
        step = snapshot_step(t1 - t0)
        instants = np.arange(t0, t1 - 0.25 * step, step)
        rx, ry = robot_at(path, instants)
        for ti, xi, yi in zip(instants, rx, ry):
            colour = cmap(norm(ti - t0))
            near = [(ox, oy) for _, ox, oy in tracks.at(ti) if math.hypot(ox - xi, oy - yi) <= radius + NEAR]
            draw_discs(ax, near, radius, colour, alpha=0.2, zorder=3)
            ax.plot(xi, yi, marker="o", markersize=5, markerfacecolor=colour, markeredgecolor="black",
                    markeredgewidth=0.6, linestyle="none", zorder=7)
        if approach is not None and outcome != "collision":
            _, (px, py), (ox, oy), _ = approach
            ax.add_patch(Circle((ox, oy), radius, fill=False, edgecolor="black", linewidth=1.0, linestyle="--",
                                zorder=6))
            ax.plot([px, ox], [py, oy], color="black", linewidth=0.8, zorder=6)
        if outcome in OUTCOME_STYLE:  # the obstacles near the robot when the trial failed, in the outcome's colour
            near = [(ox, oy) for _, ox, oy in tracks.at(t1) if math.hypot(ox - x[-1], oy - y[-1]) <= radius + 0.5]
            draw_discs(ax, near, radius, OUTCOME_STYLE[outcome][1], alpha=0.25, linewidth=1.0, zorder=5)
    draw_path(ax, path, norm)
    draw_end(ax, path, outcome)
    return step


def draw_path(ax, path, norm, linewidth=2.0, alpha=1.0):
    """An executed path as a line coloured by the time since its start (norm, TIME_CMAP)."""
    t, x, y = path
    if len(t) < 2:
        return
    points = np.column_stack([x, y]).reshape(-1, 1, 2)
    segments = LineCollection(np.concatenate([points[:-1], points[1:]], axis=1), cmap=plt.get_cmap(TIME_CMAP),
                              norm=norm, linewidths=linewidth, alpha=alpha, zorder=4)
    segments.set_array(0.5 * (t[:-1] + t[1:]) - t[0])
    ax.add_collection(segments)


def draw_end(ax, path, outcome, scale=1.0):
    """The end of a failed trial's path, marked by its outcome (OUTCOME_STYLE); nothing for a success."""
    if outcome in OUTCOME_STYLE and len(path[0]):
        marker, colour, size, _ = OUTCOME_STYLE[outcome]
        ax.plot(path[1][-1], path[2][-1], marker=marker, color=colour, markersize=size * scale,
                markeredgecolor="black", markeredgewidth=0.6, linestyle="none", zorder=9)


def trial_legend_handles(geometry, outcomes, pedestrians="tracks", approach=True, obstacles=True):
    """Proxy artists for a legend of draw_trial's figures; outcomes: the outcomes shown, approach: whether a closest
    approach is drawn, obstacles: whether any obstacle was recorded."""
    cmap = plt.get_cmap(TIME_CMAP)
    handles = [Line2D([], [], marker="^", color="black", linestyle="none", markersize=8, label="start")]
    if geometry["goal"] is not None:
        handles.append(Line2D([], [], marker="*", color="white", markeredgecolor="black", markeredgewidth=0.8,
                              linestyle="none", markersize=12, label="goal"))
        handles.append(Line2D([], [], color="black", linewidth=1.2, linestyle=":",
                              label=f"goal tolerance circle ({geometry['goal_tolerance']:g} m)"))
    if geometry["boundary"] is not None:
        handles.append(Line2D([], [], color="black", linewidth=1.2,
                              label=f"workspace boundary ({geometry['boundary'][0]})"))
    handles.append(Line2D([], [], color=cmap(0.45), linewidth=2.0, label="robot path (colour: time)"))
    if obstacles and pedestrians == "samples":
        handles.append(Line2D([], [], color="0.8", marker="s", markerfacecolor=cmap(0.45), markeredgewidth=0,
                              markersize=4, label="pedestrians every 0.2 s (colour: time)"))
    elif obstacles:
        handles.append(Line2D([], [], color="0.78", linewidth=0.8, label="obstacle tracks"))
    if geometry["safe_distance"] is not None and obstacles:
        c_s = geometry["safe_distance"]
        handles.append(Line2D([], [], marker="o", markersize=5, markerfacecolor=cmap(0.45), markeredgecolor="black",
                              linestyle="none", label="robot at the snapshot instants"))
        handles.append(Patch(facecolor=cmap(0.45), alpha=0.35, edgecolor=cmap(0.45),
                             label=f"obstacles' safe-distance discs (C_s = {c_s:g} m) then, if within {NEAR:g} m"))
        if approach:
            handles.append(Line2D([], [], color="black", linewidth=0.8, linestyle="--",
                                  label="closest approach (min clearance): disc dashed"))
    for outcome in ("collision", "timeout", "planner_failure"):
        if outcome in outcomes:
            marker, colour, size, label = OUTCOME_STYLE[outcome]
            handles.append(Line2D([], [], marker=marker, color=colour, markeredgecolor="black", markeredgewidth=0.6,
                                  markersize=size, linestyle="none", label=label))
    return handles


def plot_trajectory(scenario, trial, outcome, scene_rows, path_rows, planner, out, geometry=None,
                    min_clearance=None):
    """One trial's figure (the paper's Fig. 6): the pedestrians every 0.2 s and the robot's executed path, time as
    colour, in the scene (geometry, from scene_geometry; without it only what the CSV rows give), with the
    safe-distance discs at a few instants and the closest approach; min_clearance is runs.csv's, for the title."""
    geometry = geometry or scene_geometry({}, scenario)
    path = path_arrays(path_rows)
    tracks = Tracks(scene_rows)
    duration = path[0][-1] - path[0][0] if len(path[0]) > 1 else 1.0
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=max(1e-6, duration))
    approach = matching_approach(closest_approach(path, tracks), geometry, min_clearance)
    fig, ax = plt.subplots(figsize=(7.5, 7.8))
    step = draw_trial(ax, geometry, path, tracks, outcome, norm, pedestrians="samples", approach=approach)
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=TIME_CMAP), ax=ax,
                 label="time since the trial's start (s)", shrink=0.75, pad=0.02)
    scene_limits(ax, geometry, path)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.2)
    title = f"{SHORT.get(scenario, scenario)}: {planner}, trial {trial} ({outcome}), {duration:.1f} s"
    details = []
    if min_clearance is not None and math.isfinite(min_clearance):
        details.append(f"min clearance {min_clearance:.3f} m")
    if step is not None:
        details.append(f"discs every {step:g} s")
    wrap_text(fig, ax.set_title(title + ("\n" + ", ".join(details) if details else ""), fontsize=11),
              fig.get_figwidth() - 0.3)
    # At the bottom of the figure, so that it never hides the robot's path.
    handles = trial_legend_handles(geometry, {outcome}, pedestrians="samples", approach=approach is not None,
                                   obstacles=len(tracks) > 0)
    legend_below(fig, handles, frameon=False)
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
    geometry_of = {}  # scenario -> scene_geometry, from the first folder that ran it
    for directory in args.results:
        summary = os.path.join(directory, "summary_full.csv")
        if not os.path.exists(summary):
            sys.exit(f"plot_results: {summary}: no such file (is {directory} a stplan sweep output folder?)")
        parameter, rows = load(directory)
        by_parameter.setdefault(parameter, []).extend(rows)
        info = batch_info(directory)
        if parameter == "scenario" and info.get("oracle") != "true":
            scenes.extend(read_csv(os.path.join(directory, "scenes.csv")))
            paths.extend(read_csv(os.path.join(directory, "trajectories.csv")))
            runs.extend(read_csv(os.path.join(directory, "runs.csv")))
            for _, scenario, _ in setting_descriptions(info) or [(s, s, "") for s in {r["scenario"] for r in rows}]:
                geometry_of.setdefault(scenario, scene_geometry(info, scenario, scenario))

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
        path_of, scene_of, outcome_of, clearance_of = defaultdict(list), defaultdict(list), {}, {}
        for r in paths:
            if r["planner"] == planner:
                path_of[(r["scenario"], int(r["trial"]))].append(r)
        for r in scenes:
            scene_of[(r["scenario"], int(r["trial"]))].append(r)
        for r in runs:
            if r["planner"] == planner:
                outcome_of[(r["scenario"], int(r["trial"]))] = r["outcome"]
                clearance_of[(r["scenario"], int(r["trial"]))] = float(r["min_clearance"])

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
            # C_s checked against the recorded trials' closest approaches (check_safe_distance).
            geometry = check_safe_distance(
                geometry_of.get(scenario) or scene_geometry({}, scenario),
                [(clearance_of[(scenario, t)], closest_approach(path_arrays(path_of[(scenario, t)]),
                                                                Tracks(scene_of[(scenario, t)])))
                 for t in recorded if (scenario, t) in clearance_of],
                f"plot_results: {scenario}")
            out = os.path.join(args.out, f"trajectory_{scenario}.png")
            plot_trajectory(scenario, chosen, outcome, scene, path, planner, out, geometry, clearance_of.get(key))
            written.append(out)
    for w in written:
        print(f"plot_results: wrote {w}")


if __name__ == "__main__":
    main()
