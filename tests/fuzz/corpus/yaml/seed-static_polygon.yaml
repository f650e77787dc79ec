# A wall segment just above the straight line from start to goal: the straight motion passes 0.1 m below it
# (valid, but closer than the back end's safety margin), and a pillar far away.
name: static_polygon
boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}
start: [0, 5]
goal: [10, 5]
limits: {v_max: 1.8, safe_distance: 0.3}
static_obstacles:
  - {polygon: [[4, 5.1], [6, 5.1], [6, 6], [4, 6]]}
  - polygon: [[8, 1], [9, 1], [8.5, 2]]
    margin: 0.2
