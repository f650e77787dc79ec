# A corridor 0.2 m tall (y in [4.9, 5.1]) and a standing disc of 0.45 m safe distance at (5, 5) that closes it
# until it disappears at 3 s. The robot (1.8 m/s per axis) must wait for the door; the earliest arrival at the goal
# is known in closed form: at 3 s the robot can be at best at x = 5 - sqrt(0.45^2 - 0.1^2) (on the corridor's edge,
# y = 5.1), and then runs at full speed to x = 9, so it arrives at 3 + (4 + sqrt(0.1925)) / 1.8 = 5.46597 s.
# Used by tests/planners/SafeIntervalPlannerTest.cpp.
name: sipp_door
boundary: {shape: rectangle, lower: [0, 4.9], upper: [10, 5.1]}
start: [1, 5]
goal: [9, 5]
limits: {v_max: 1.8, safe_distance: 0.3}
duration: 30
obstacles:
  - {start: [5, 5], velocity: [0, 0], radius: 0.45, appear: 0, disappear: 3}
