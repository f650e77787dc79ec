boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [-1, 5]
goal: [10, 5]
