# Sensing: a wedge of five under leader_follower in the open. Each follower senses the
# leader (and every robot its repulsion) with a Gaussian error of 1.0 m in position and
# 1.0 m/s in velocity per axis, a fresh draw each step. worlds/sensing/noise_{low,mid,high}.yaml
# take 0.1, 0.3 and 1.0: the shape error grows with the error (mean 0.12, 0.15, 0.31 m).
name: noise_high
seed: 1
time: {dt: 0.01, duration: 60}
goal: {position: [60, 0], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: f1, position: [-2.5, 2.5]}
  - {name: f2, position: [-2.5, -2.5]}
  - {name: f3, position: [-5, 5]}
  - {name: f4, position: [-5, -5]}
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
controller:
  type: leader_follower
  goal_gain: 0.05
  damping: 0.5
  robot_range: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
record: {every: 10}
sensing: {noise: {position: 1.0, velocity: 1.0}}
expect: {collision_free: true, touch_goal_within: 55, shape_error_below: 0.65}   # the arrival; it ends 1.9 m off
