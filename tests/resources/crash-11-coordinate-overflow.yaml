boundary: {shape: rectangle, lower: [0, 0], upper: [1e308, 10]}
start: [0, 5]
goal: [10, 5]
