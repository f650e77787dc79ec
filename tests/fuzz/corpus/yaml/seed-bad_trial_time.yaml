boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
trial_time: [5, 1]
