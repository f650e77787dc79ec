boundary: {shape: circle, center: [5, 5], radius: 5}
start: [0, 5]
goal: [10, 6]
