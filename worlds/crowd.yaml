# A crowd: 1000 followers scattered among 100 obstacles behind one leader. This is
# the benchmark scene (bench/ rescales it to N robots at the same density) and a
# sample of the generators. The attraction gain is small because every robot
# attracts every other one: the pull on a robot grows with the crowd.
name: crowd
seed: 3
time: {dt: 0.01, duration: 30}
arena: {min: [0, 0], max: [80, 64]}
controller:
  robot_attraction: 0.00001
  goal_gain: 0.05
  robot_repulsion: 0.05
  robot_range: 1.0
  obstacle_repulsion: 0.05
  obstacle_range: 1.0
  sigma: 0.5
  damping: 0.5
  max_accel: 2.0
  max_speed: 1.0
goal: {position: [78, 32], tolerance: 2.0}
robot_defaults: {radius: 0.25, mass: 1.0}
robots:
  - {name: leader, position: [2, 32], leader: true}
  - {generate: random, name: r, region: {min: [4, 0], max: [68, 64]}, count: 1000, min_separation: 0.3}
obstacles:
  - {generate: random, name: o, region: {min: [4, 0], max: [68, 64]}, count: 100, radius: 1.0, min_separation: 2.0}
record: {every: 50}
