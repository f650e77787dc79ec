# Obstacles cover the start and the goal at time 0, but not at the first trial start time (2 s).
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
trial_time: [2, 4]
obstacles:
  - {start: [9.8, 5], velocity: [0, 0], appear: 0, disappear: 1}
  - {start: [0, 5], velocity: [0, 1]}
