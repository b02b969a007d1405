# The U of u_goal_close with its goal just behind the back wall (2.5 m): a follower that
# leaves the cup last is drawn back into it, toward the leader beyond the wall, unless the
# escape brings it round. Two followers start at random behind the leader (the seed draws
# them); alpha 0.05.
# Under either escape every seed reaches the goal with the team (stall_test.cpp
# "EscapesTakeTheWholeTeamOut"); with stall.escape none, none does.
name: held_goal_behind
seed: 0
time: {dt: 0.01, duration: 400}
arena: {min: [0, 0], max: [80, 80]}
goal: {position: [48.500, 40.000], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [24.000, 40.000], leader: true}
  - {generate: random, name: f, count: 2, region: {min: [17, 36], max: [22, 44]}, min_separation: 1.5}
controller:
  type: apf
  alpha: 0.05
  goal_gain: 0.1
  beta: 1.0
  rho0: 2.0
  obstacle_repulsion: 0.2
  obstacle_range: 1.5
  damping: 0.5
obstacles:
  - {name: u0, position: [38.706, 35.170], radius: 1}
  - {name: u1, position: [39.836, 35.003], radius: 1}
  - {name: u2, position: [40.975, 35.096], radius: 1}
  - {name: u3, position: [42.064, 35.446], radius: 1}
  - {name: u4, position: [43.044, 36.033], radius: 1}
  - {name: u5, position: [43.865, 36.828], radius: 1}
  - {name: u6, position: [44.484, 37.789], radius: 1}
  - {name: u7, position: [44.869, 38.865], radius: 1}
  - {name: u8, position: [45.000, 40.000], radius: 1}
  - {name: u9, position: [44.869, 41.135], radius: 1}
  - {name: u10, position: [44.484, 42.211], radius: 1}
  - {name: u11, position: [43.865, 43.172], radius: 1}
  - {name: u12, position: [43.044, 43.967], radius: 1}
  - {name: u13, position: [42.064, 44.554], radius: 1}
  - {name: u14, position: [40.975, 44.904], radius: 1}
  - {name: u15, position: [39.836, 44.997], radius: 1}
  - {name: u16, position: [38.706, 44.830], radius: 1}
stall: {escape: virtual_obstacle}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 400, follower_distance_below: 4}
