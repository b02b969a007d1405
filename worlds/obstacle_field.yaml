# A denser field: eight followers on a ring around the leader cross 40 randomly
# placed obstacles (seeded, so every run has the same field).
name: obstacle_field
seed: 7
time: {dt: 0.01, duration: 250}
arena: {min: [0, 0], max: [100, 60]}
controller:
  alpha: 0.01
  goal_gain: 0.3
  beta: 1.0
  rho0: 3.0
  obstacle_repulsion: 0.2
  obstacle_range: 1.5
  damping: 0.3
  max_accel: 2.0
  max_speed: 2.0
goal: {position: [90, 30], tolerance: 1.5}
robots:
  - {name: leader, position: [12, 30], leader: true}
  - {generate: ring, name: ring, center: [12, 30], ring_radius: 3, count: 8}
obstacles:
  - generate: random
    name: rock
    region: {min: [28, 5], max: [75, 55]}
    count: 40
    radius: 1.2
    min_separation: 3.0
record: {every: 20}
expect: {collision_free: true, reach_goal_within: 250}
