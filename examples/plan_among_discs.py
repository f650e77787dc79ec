"""Plans with ST among a few moving discs built from numpy arrays and draws it: the discs' safe-distance circles
and the robot at five times (coloured by time, as the path), start and goal. Writes plan_among_discs.png (or the
path given). Run with the module on the path: PYTHONPATH=build/python /usr/bin/python3 examples/plan_among_discs.py"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

import stplan

# id: (position at t = 0, velocity in m/s); each track holds a disc's positions at 0 and 20 s, linear in between.
discs = {1: ((5.0, 1.0), (0.0, 1.0)), 2: ((3.0, 9.0), (0.3, -1.2)), 3: ((9.0, 8.0), (-0.8, -0.6)),
         4: ((7.5, 2.0), (-0.2, 0.9))}
tracks = np.array([[i, t, p[0] + v[0] * t, p[1] + v[1] * t] for i, (p, v) in discs.items() for t in (0.0, 20.0)])
scenario = stplan.scenario_from_arrays(tracks, 0.6, boundary={"lower": (0, 0), "upper": (10, 10)},
                                       start=(0, 5), goal=(10, 5))
plan = stplan.plan(scenario, "ST", t=1.0, time_limit=1.0)  # at t = 1 the discs' velocities have been observed
path = plan.path
print(plan)

fig, ax = plt.subplots(figsize=(6.5, 6))
cmap, norm = plt.cm.viridis, plt.Normalize(path[0, 4], path[-1, 4])
for t in np.linspace(path[0, 4], path[-1, 4], 5):
    for _, x, y, radius in scenario.obstacles_at(t):
        ax.add_patch(plt.Circle((x, y), radius, color=cmap(norm(t)), fill=False, lw=1.5))
    ax.plot(np.interp(t, path[:, 4], path[:, 0]), np.interp(t, path[:, 4], path[:, 1]), "o", color=cmap(norm(t)))
lines = LineCollection(np.stack([path[:-1, :2], path[1:, :2]], axis=1), cmap=cmap, norm=norm, lw=3)
lines.set_array(path[:-1, 4])
ax.add_collection(lines)
ax.add_patch(plt.Rectangle((0, 0), 10, 10, fill=False, color="0.5"))  # the workspace
ax.plot(*scenario.start, "ks", ms=8, label="start")
ax.plot(*scenario.goal, "k*", ms=14, label="goal")
fig.colorbar(lines, ax=ax, label="t (s)")
ax.set(xlim=(-0.3, 10.3), ylim=(-0.3, 10.3), aspect="equal", xlabel="x (m)", ylabel="y (m)",
       title=f"ST among {len(discs)} moving discs: {plan.status}, {path[-1, 4] - path[0, 4]:.2f} s to the goal")
ax.legend(loc="upper left")
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "plan_among_discs.png", dpi=110, bbox_inches="tight")
