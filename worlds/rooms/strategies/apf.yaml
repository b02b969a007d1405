# worlds/rooms/strategies: the comparison scene of worlds/compare/apf.yaml in a room: the
# arena's four walls round it, and the rock a crate (a box turned 20 degrees: the others'
# diamond, turned 45, holds apf's leader at its point). Same law and gains.
name: room_apf
time: {dt: 0.01, duration: 150}
arena: {min: [0, 0], max: [80, 50], walls: true}
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: upper, position: [42, 29.5], radius: 3}   # a 3 m gap on the way
  - {name: lower, position: [42, 20.5], radius: 3}
  - {name: crate, position: [56, 23], box: [3, 3], angle: 20}
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
record: {every: 10}
controller:
  type: apf
  alpha: 0.02
  goal_gain: 0.1
  beta: 1.0
  rho0: 3.0
  obstacle_repulsion: 0.2
  obstacle_range: 1.5
  sigma: 1.0
  damping: 0.3
  max_accel: 2.0
  max_speed: 2.0
expect: {collision_free: true, reach_goal_within: 120, stalled: false}
