# The start is closer to the polygon than its margin.
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [1, 5]
goal: [10, 5]
static_obstacles:
  - {polygon: [[1.2, 4], [2, 4], [2, 6], [1.2, 6]], margin: 0.3}
