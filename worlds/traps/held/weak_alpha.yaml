# The large U of u_large_north (mouth south, goal 10 m behind the back wall), with weak
# mutual attraction (alpha 0.02): the leader's pull on its followers is a fifth of
# u_large_north's, so a leader steered out of the trap alone leaves them in the cup. Two
# followers start at random behind the leader (the seed draws them).
# Under either escape every seed reaches the goal with the team (stall_test.cpp
# "EscapesTakeTheWholeTeamOut"); with stall.escape none, none does.
name: held_weak_alpha
seed: 0
time: {dt: 0.01, duration: 400}
arena: {min: [0, 0], max: [80, 80]}
goal: {position: [40.000, 59.200], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [38.500, 24.000], leader: true}
  - {generate: random, name: f, count: 2, region: {min: [34, 17], max: [43, 22]}, min_separation: 1.5}
controller:
  type: apf
  alpha: 0.02
  goal_gain: 0.1
  beta: 1.0
  rho0: 2.0
  obstacle_repulsion: 0.2
  obstacle_range: 1.5
  damping: 0.5
obstacles:
  - {name: u0, position: [47.727, 37.929], radius: 1.2}
  - {name: u1, position: [47.964, 39.240], radius: 1.2}
  - {name: u2, position: [47.980, 40.571], radius: 1.2}
  - {name: u3, position: [47.774, 41.886], radius: 1.2}
  - {name: u4, position: [47.354, 43.149], radius: 1.2}
  - {name: u5, position: [46.730, 44.325], radius: 1.2}
  - {name: u6, position: [45.920, 45.381], radius: 1.2}
  - {name: u7, position: [44.945, 46.288], radius: 1.2}
  - {name: u8, position: [43.834, 47.021], radius: 1.2}
  - {name: u9, position: [42.617, 47.560], radius: 1.2}
  - {name: u10, position: [41.327, 47.889], radius: 1.2}
  - {name: u11, position: [40.000, 48.000], radius: 1.2}
  - {name: u12, position: [38.673, 47.889], radius: 1.2}
  - {name: u13, position: [37.383, 47.560], radius: 1.2}
  - {name: u14, position: [36.166, 47.021], radius: 1.2}
  - {name: u15, position: [35.055, 46.288], radius: 1.2}
  - {name: u16, position: [34.080, 45.381], radius: 1.2}
  - {name: u17, position: [33.270, 44.325], radius: 1.2}
  - {name: u18, position: [32.646, 43.149], radius: 1.2}
  - {name: u19, position: [32.226, 41.886], radius: 1.2}
  - {name: u20, position: [32.020, 40.571], radius: 1.2}
  - {name: u21, position: [32.036, 39.240], radius: 1.2}
  - {name: u22, position: [32.273, 37.929], radius: 1.2}
stall: {escape: virtual_obstacle}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 400, follower_distance_below: 4}
