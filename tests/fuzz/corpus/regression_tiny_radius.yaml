goal: {position: [10, 0]}
robot_defaults: {radius: 1e-30}
robots:
  - {name: a, position: [3, 3], leader: true}
  - {name: b, position: [3, 3]}
