# robot_attraction is apf's; leader_follower does not read it.
controller:
  type: leader_follower
  formation_gain: 1
  robot_attraction: 0.1
formation: {shape: wedge}
goal: {position: [10, 0]}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: f1, position: [-2, 2]}
