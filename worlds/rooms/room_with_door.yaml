# A room 20 m x 30 m with a door 6 m wide in its east wall: the paper's team (apf) starts
# inside, files out through the door and gathers again on its way to the goal. The room
# is one wall polyline: one obstacle, one term at its nearest point (docs/rooms.md).
name: room_with_door
seed: 1
time: {dt: 0.01, duration: 150}
controller:
  type: apf
  alpha: 0.02
  goal_gain: 0.1
  beta: 1.0
  rho0: 3.0
  obstacle_repulsion: 0.05
  obstacle_range: 1.0
  damping: 0.3
  max_accel: 2.0
  max_speed: 2.0
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [30, 25], leader: true}
  - {name: follower1, position: [25, 15]}
  - {name: follower2, position: [25, 35]}
  - {name: follower3, position: [23, 25]}
obstacles:
  - {name: room, thickness: 0.3, wall: [[40, 22], [40, 10], [20, 10], [20, 40], [40, 40], [40, 28]]}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 120, follower_distance_below: 8}
