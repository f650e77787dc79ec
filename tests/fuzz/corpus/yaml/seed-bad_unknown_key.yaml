boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
obstacles:
  - start: [5, 5]
    velocity: [0, 1]
  - start: [5, 8]
    velocty: [0, 1]
