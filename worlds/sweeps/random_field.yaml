# The paper's controller and team (worlds/paper.yaml) crossing a field of 12 obstacles
# placed at random from the seed: the base world of worlds/sweeps/paper_beta.yaml.
name: random_field
seed: 0
time: {dt: 0.01, duration: 150, stop_at_goal: true}
arena: {min: [0, 0], max: [80, 50]}
controller:
  type: apf
  alpha: 0.02
  goal_gain: 0.1
  beta: 1.0
  rho0: 3.0
  obstacle_repulsion: 0.2
  obstacle_range: 1.5
  sigma: 1.0
  damping: 0.3
  max_accel: 2.0
  max_speed: 2.0
  obstacle_force: paper
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {generate: random, name: rock, count: 12, radius: 1.5, region: {min: [33, 8], max: [62, 42]}, min_separation: 3}
record: {every: 50}
expect: {collision_free: true, reach_goal_within: 120}
