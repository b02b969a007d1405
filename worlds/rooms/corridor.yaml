# A corridor 3.5 m wide between two walls: the paper's team (apf) has to narrow from its
# spread to a file to pass, and spreads again beyond it. Each wall is one obstacle, one
# term at its nearest point, however long (docs/rooms.md).
name: corridor
seed: 1
time: {dt: 0.01, duration: 150}
arena: {min: [0, 0], max: [80, 50], walls: true}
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
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: north, wall: [[30, 45], [35, 26.75], [55, 26.75]], thickness: 0.5}
  - {name: south, wall: [[30, 5], [35, 23.25], [55, 23.25]], thickness: 0.5}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 120}
