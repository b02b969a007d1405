# The U trap of worlds/traps/held/goal_behind.yaml with its goal 3.5 m behind the back
# wall: the team drives into the cup, where every strategy stalls, and the escapes only
# guess their way out (docs/escapes.md). With `plan`, the leader follows a path planned
# round the cup's outside from the start, and the team never enters it.
name: paths_u_trap
seed: 0
time: {dt: 0.01, duration: 300}
arena: {min: [0, 0], max: [80, 80]}
goal: {position: [48.500, 40.000], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [24.000, 40.000], leader: true}
  - {name: f1, position: [21, 42]}
  - {name: f2, position: [21, 38]}
controller: {type: apf, alpha: 0.05, goal_gain: 0.1, beta: 1.0, rho0: 2.0, obstacle_repulsion: 0.2, obstacle_range: 1.5, damping: 0.5}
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
plan: {type: grid_astar, resolution: 0.1, clearance: auto}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 300, follower_distance_below: 4}
