# worlds/rooms/strategies: the comparison scene of worlds/compare/virtual_structure.yaml in a room: the
# arena's four walls round it, and the rock a crate (a box turned 45 degrees). Same law and gains.
name: room_virtual_structure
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
  - {name: crate, position: [56, 23], box: [2.5, 2.5], angle: 45}
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
record: {every: 10}
controller:
  type: virtual_structure
  goal_gain: 0.05          # alpha_g, 1/s^2
  damping: 0.5             # k_d, 1/s
  robot_range: 2.0         # m (clearance)
  obstacle_repulsion: 0.6  # beta_o
  obstacle_range: 1.5      # m (clearance)
  max_accel: 2.0
  max_speed: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
expect: {collision_free: true, reach_goal_within: 80, formed_within: 20}
