# A column of discs at x = 5 moving up at 1 m/s, 0.5 m apart (closed for a 0.3 m safe distance) but for one
# gap: the discs at 2.5 and 3.0 are missing, so the gap's centre is at y = 2.75 + t and it is free for
# |y - (2.75 + t)| < 0.45. The straight line to the goal is blocked; the robot must cross x = 5 in the gap.
# Used by tests/planners/StateTimeAStarTest.cpp.
name: moving_gap
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
limits: {v_max: 1.8, safe_distance: 0.3}
duration: 30
obstacles:
  - {start: [5, -10], velocity: [0, 1]}
  - {start: [5, -9.5], velocity: [0, 1]}
  - {start: [5, -9], velocity: [0, 1]}
  - {start: [5, -8.5], velocity: [0, 1]}
  - {start: [5, -8], velocity: [0, 1]}
  - {start: [5, -7.5], velocity: [0, 1]}
  - {start: [5, -7], velocity: [0, 1]}
  - {start: [5, -6.5], velocity: [0, 1]}
  - {start: [5, -6], velocity: [0, 1]}
  - {start: [5, -5.5], velocity: [0, 1]}
  - {start: [5, -5], velocity: [0, 1]}
  - {start: [5, -4.5], velocity: [0, 1]}
  - {start: [5, -4], velocity: [0, 1]}
  - {start: [5, -3.5], velocity: [0, 1]}
  - {start: [5, -3], velocity: [0, 1]}
  - {start: [5, -2.5], velocity: [0, 1]}
  - {start: [5, -2], velocity: [0, 1]}
  - {start: [5, -1.5], velocity: [0, 1]}
  - {start: [5, -1], velocity: [0, 1]}
  - {start: [5, -0.5], velocity: [0, 1]}
  - {start: [5, 0], velocity: [0, 1]}
  - {start: [5, 0.5], velocity: [0, 1]}
  - {start: [5, 1], velocity: [0, 1]}
  - {start: [5, 1.5], velocity: [0, 1]}
  - {start: [5, 2], velocity: [0, 1]}
  - {start: [5, 3.5], velocity: [0, 1]}
  - {start: [5, 4], velocity: [0, 1]}
  - {start: [5, 4.5], velocity: [0, 1]}
  - {start: [5, 5], velocity: [0, 1]}
  - {start: [5, 5.5], velocity: [0, 1]}
  - {start: [5, 6], velocity: [0, 1]}
  - {start: [5, 6.5], velocity: [0, 1]}
  - {start: [5, 7], velocity: [0, 1]}
  - {start: [5, 7.5], velocity: [0, 1]}
  - {start: [5, 8], velocity: [0, 1]}
  - {start: [5, 8.5], velocity: [0, 1]}
  - {start: [5, 9], velocity: [0, 1]}
  - {start: [5, 9.5], velocity: [0, 1]}
  - {start: [5, 10], velocity: [0, 1]}
  - {start: [5, 10.5], velocity: [0, 1]}
  - {start: [5, 11], velocity: [0, 1]}
  - {start: [5, 11.5], velocity: [0, 1]}
  - {start: [5, 12], velocity: [0, 1]}
  - {start: [5, 12.5], velocity: [0, 1]}
  - {start: [5, 13], velocity: [0, 1]}
  - {start: [5, 13.5], velocity: [0, 1]}
  - {start: [5, 14], velocity: [0, 1]}
  - {start: [5, 14.5], velocity: [0, 1]}
  - {start: [5, 15], velocity: [0, 1]}
  - {start: [5, 15.5], velocity: [0, 1]}
  - {start: [5, 16], velocity: [0, 1]}
  - {start: [5, 16.5], velocity: [0, 1]}
  - {start: [5, 17], velocity: [0, 1]}
  - {start: [5, 17.5], velocity: [0, 1]}
  - {start: [5, 18], velocity: [0, 1]}
  - {start: [5, 18.5], velocity: [0, 1]}
  - {start: [5, 19], velocity: [0, 1]}
  - {start: [5, 19.5], velocity: [0, 1]}
  - {start: [5, 20], velocity: [0, 1]}
