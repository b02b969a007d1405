goal: {position: [10, 0]}
controller: {goal_gain: 1e160}
robots:
  - {name: a, position: [0, 0], leader: true, mass: 1e-300}
