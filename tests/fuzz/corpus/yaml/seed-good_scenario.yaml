# A wall of obstacles crossing the robot's path, with every key used once.
name: gap_wall
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
limits: {v_max: 1.2, safe_distance: 0.25}
duration: 30
trial_time: [0, 5]
obstacles:
  - {start: [5, 0], velocity: [0, 1], radius: 0.5, appear: 0, disappear: 20}
  - {start: [6, 10], velocity: [0, -0.5]}
  - start: [2, 2]
    velocity: [0.1, 0.2]
    appear: 3
