boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
trial_time: [2, 10]
obstacles:
  - {start: [5, 9], velocity: [0, 0]}
  - {start: [-2, 5.1], velocity: [1, 0], radius: 0.3}
