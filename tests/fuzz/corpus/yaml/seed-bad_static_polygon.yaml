# The polygon crosses itself (a bow tie).
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
static_obstacles:
  - {polygon: [[4, 4], [6, 6], [6, 4], [4, 7]]}
