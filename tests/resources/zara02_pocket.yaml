# The pocket of crowds_zara02 at 322 s: four pedestrians stand still around the robot, open
# only on the side away from the goal, which lies beyond them. A search to which waiting is free waits here until the
# trial times out (crowds_zara02, seed 2, trial 11 crept 24 s at (6.12, 4.75)); the way out is to back out and go
# round. Used by tests/benchmarks/ClosedLoopRunnerTest.cpp.
name: zara02_pocket
boundary: {shape: rectangle, lower: [0, 0], upper: [15, 12]}
start: [6.0, 4.75]
goal: [14, 6]
limits: {v_max: 1.8, safe_distance: 0.4}
duration: 60
trial_time: [0, 5]
obstacles:
  - {start: [6.06, 5.16], velocity: [0, 0]}
  - {start: [6.49, 5.01], velocity: [0, 0]}
  - {start: [6.87, 4.22], velocity: [0, 0]}
  - {start: [6.04, 4.34], velocity: [0, 0]}
