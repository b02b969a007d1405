# A small U trap, mouth west, goal east.
# A U of 13 discs (radius 0.8 m) on an arc of 4 m around (40, 40), spanning +-105 degrees
# about the direction 0 degrees (toward the goal, 10 m behind the back wall); the mouth
# faces the start. Gaps between discs: -0.38 m, narrower than a robot.
name: u_small_east
seed: 0
time: {dt: 0.01, duration: 300}
arena: {min: [0, 0], max: [80, 80]}
goal: {position: [54.800, 40.000], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [24.000, 40.000], leader: true}
  - {name: f1, position: [21.000, 42.000]}
  - {name: f2, position: [21.000, 38.000]}
controller:
  type: apf
  alpha: 0.1
  goal_gain: 0.1
  beta: 1.0
  rho0: 2.0
  obstacle_repulsion: 0.2
  obstacle_range: 1.5
  damping: 0.5
obstacles:
  - {name: u0, position: [38.965, 36.136], radius: 0.8}
  - {name: u1, position: [40.174, 36.004], radius: 0.8}
  - {name: u2, position: [41.368, 36.241], radius: 0.8}
  - {name: u3, position: [42.435, 36.827], radius: 0.8}
  - {name: u4, position: [43.277, 37.706], radius: 0.8}
  - {name: u5, position: [43.815, 38.797], radius: 0.8}
  - {name: u6, position: [44.000, 40.000], radius: 0.8}
  - {name: u7, position: [43.815, 41.203], radius: 0.8}
  - {name: u8, position: [43.277, 42.294], radius: 0.8}
  - {name: u9, position: [42.435, 43.173], radius: 0.8}
  - {name: u10, position: [41.368, 43.759], radius: 0.8}
  - {name: u11, position: [40.174, 43.996], radius: 0.8}
  - {name: u12, position: [38.965, 43.864], radius: 0.8}
stall: {escape: random_walk}
record: {every: 10}
expect: {collision_free: true, stalled: true, reach_goal_within: 300}
