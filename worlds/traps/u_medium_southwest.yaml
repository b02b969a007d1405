# A medium U trap turned 225 degrees: mouth north-east, goal south-west; the team starts 1 m off its axis.
# A U of 19 discs (radius 1 m) on an arc of 6 m around (40, 40), spanning +-105 degrees
# about the direction 225 degrees (toward the goal, 8 m behind the back wall); the mouth
# faces the start. Gaps between discs: -0.78 m, narrower than a robot.
name: u_medium_southwest
seed: 0
time: {dt: 0.01, duration: 300}
arena: {min: [0, 0], max: [80, 80]}
goal: {position: [29.393, 29.393], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [50.607, 52.021], leader: true}
  - {name: f1, position: [54.142, 52.728]}
  - {name: f2, position: [51.314, 55.556]}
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
  - {name: u0, position: [37.000, 45.196], radius: 1}
  - {name: u1, position: [36.011, 44.482], radius: 1}
  - {name: u2, position: [35.187, 43.583], radius: 1}
  - {name: u3, position: [34.562, 42.536], radius: 1}
  - {name: u4, position: [34.162, 41.384], radius: 1}
  - {name: u5, position: [34.003, 40.175], radius: 1}
  - {name: u6, position: [34.091, 38.958], radius: 1}
  - {name: u7, position: [34.424, 37.785], radius: 1}
  - {name: u8, position: [34.987, 36.703], radius: 1}
  - {name: u9, position: [35.757, 35.757], radius: 1}
  - {name: u10, position: [36.703, 34.987], radius: 1}
  - {name: u11, position: [37.785, 34.424], radius: 1}
  - {name: u12, position: [38.958, 34.091], radius: 1}
  - {name: u13, position: [40.175, 34.003], radius: 1}
  - {name: u14, position: [41.384, 34.162], radius: 1}
  - {name: u15, position: [42.536, 34.562], radius: 1}
  - {name: u16, position: [43.583, 35.187], radius: 1}
  - {name: u17, position: [44.482, 36.011], radius: 1}
  - {name: u18, position: [45.196, 37.000], radius: 1}
stall: {escape: random_walk}
record: {every: 10}
expect: {collision_free: true, stalled: true, reach_goal_within: 300}
