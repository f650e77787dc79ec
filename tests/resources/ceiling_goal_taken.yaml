# A disc of 1 m safe distance appears on the goal at 1 s and stays: the robot (1.8 m/s per axis) needs 4.4 s to
# get there, so no path reaches the goal disc (0.3 m) in time. Used by tests/benchmarks/FeasibilityCeilingTest.cpp.
name: ceiling_goal_taken
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [1, 5]
goal: [9, 5]
limits: {v_max: 1.8, safe_distance: 0.3}
duration: 60
obstacles:
  - {start: [9, 5], velocity: [0, 0], radius: 1.0, appear: 1, disappear: 60}
