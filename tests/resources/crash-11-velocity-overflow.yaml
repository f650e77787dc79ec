boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
obstacles:
  - {start: [5, 0], velocity: [1e300, 1]}
