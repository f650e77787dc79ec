boundary:
  shape: hexagon
  center: [5, 5]
start: [0, 5]
goal: [10, 5]
