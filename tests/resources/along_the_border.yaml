# Start and goal on the same face of the workspace: the straight motion between them runs along the border, where
# obstacles entering from beyond it are seen last. One standing obstacle far away (the scenario needs none).
name: along_the_border
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 2]
goal: [0, 8]
limits: {v_max: 1.8, safe_distance: 0.3}
obstacles:
  - {start: [8, 8], velocity: [0, 0]}
