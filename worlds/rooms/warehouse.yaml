# A warehouse floor from a map_server map (worlds/maps/warehouse.yaml and .pgm, written by
# scripts/make_warehouse_map.py): six robots (apf) cross the dock past a pillar and go up the
# cross aisle between the racks. Each 8-connected run of occupied cells is one obstacle.
name: warehouse
seed: 1
time: {dt: 0.01, duration: 150}
map: ../maps/warehouse.yaml
controller:
  type: apf
  alpha: 0.02
  goal_gain: 0.1
  beta: 1.0
  rho0: 1.5
  obstacle_repulsion: 0.05
  obstacle_range: 0.8
  damping: 0.3
  max_accel: 1.0
  max_speed: 1.0
goal: {position: [30.5, 37], tolerance: 0.5}
robot_defaults: {radius: 0.25, mass: 1.0}
robots:
  - {name: leader, position: [26, 7], leader: true}
  - {name: f1, position: [24.5, 6]}
  - {name: f2, position: [27.5, 6]}
  - {name: f3, position: [26, 5]}
  - {name: f4, position: [23, 7]}
  - {name: f5, position: [29, 7]}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 120, follower_distance_below: 6}
