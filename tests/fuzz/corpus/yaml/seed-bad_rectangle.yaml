boundary: {shape: rectangle, lower: [0, 0], upper: [10, 0]}
start: [0, 0]
goal: [10, 0]
