# A corridor 2 m tall and a big disc (2.5 m safe distance) crossing it at x = 3, centre y = 2 + t: it closes the
# whole corridor from 1.5 s to 4.5 s, too early to pass in front, and leaves no way round, so the robot must wait. Used by tests/planners/StateTimeAStarTest.cpp.
name: must_wait
boundary: {shape: rectangle, lower: [0, 4], upper: [10, 6]}
start: [0, 5]
goal: [10, 5]
limits: {v_max: 1.8, safe_distance: 0.3}
duration: 30
obstacles:
  - {start: [3, 2], velocity: [0, 1], radius: 2.5}
