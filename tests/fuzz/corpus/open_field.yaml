# The paper's four robots with no obstacles: the formation contracts to its
# attraction-repulsion spacing and the leader takes it straight to the goal.
name: open_field
seed: 1
time: {dt: 0.01, duration: 120}
arena: {min: [0, 0], max: [80, 50]}
controller:
  alpha: 0.02
  goal_gain: 0.1
  beta: 1.0
  rho0: 3.0
  damping: 0.3
  max_accel: 2.0
  max_speed: 2.0
goal: {position: [70, 25], tolerance: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 90}
