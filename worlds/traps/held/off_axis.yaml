# The medium U of u_medium_southwest (mouth north-east, goal 8 m behind the back wall),
# the team 3 m off the trap's axis: the leader runs into one arm of the cup and the
# followers, drawn after it at alpha 0.03, fetch up against the other. Two followers start
# at random beside the leader (the seed draws them).
# Under either escape every seed reaches the goal with the team (stall_test.cpp
# "EscapesTakeTheWholeTeamOut"); with stall.escape none, none does.
name: held_off_axis
seed: 0
time: {dt: 0.01, duration: 400}
arena: {min: [0, 0], max: [80, 80]}
goal: {position: [29.393, 29.393], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [52.5, 49.5], leader: true}
  - {generate: random, name: f, count: 2, region: {min: [52, 51], max: [57, 56]}, min_separation: 1.5}
controller:
  type: apf
  alpha: 0.03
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
stall: {escape: virtual_obstacle}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 400, follower_distance_below: 4}
