# The U of u_medium_southwest.yaml as one wall: a polyline through its 19 disc centres,
# 2 m thick (capsules of radius 1 m), so one obstacle and one term at its nearest point
# (docs/rooms.md), where the discs were 19. The escapes read the trap from its capsules.
name: u_wall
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
  - name: u
    thickness: 2
    wall: [[37.000, 45.196], [36.011, 44.482], [35.187, 43.583], [34.562, 42.536], [34.162, 41.384], [34.003, 40.175], [34.091, 38.958], [34.424, 37.785], [34.987, 36.703], [35.757, 35.757], [36.703, 34.987], [37.785, 34.424], [38.958, 34.091], [40.175, 34.003], [41.384, 34.162], [42.536, 34.562], [43.583, 35.187], [44.482, 36.011], [45.196, 37.000]]
stall: {escape: random_walk}
record: {every: 10}
expect: {collision_free: true, stalled: true, reach_goal_within: 300}
