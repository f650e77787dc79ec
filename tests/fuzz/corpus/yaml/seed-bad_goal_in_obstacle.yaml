boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
obstacles:
  - {start: [9.8, 5], velocity: [0, 0], appear: 0, disappear: 1}
