# distance-based control of a hexagon (circle of six) over every pair: the shape forms
# up to rotation and reflection, and the shape error, minimised over rotation, measures it.
name: distance_open
time: {dt: 0.01, duration: 100}
goal: {position: [30, 5], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: r1, position: [-3, 4]}
  - {name: r2, position: [-6, 1]}
  - {name: r3, position: [-5, -3]}
  - {name: r4, position: [-2, -4]}
  - {name: r5, position: [-8, -2]}
controller:
  type: distance
  goal_gain: 0.05
  damping: 0.5
  max_speed: 1.0
  formation_gain: 0.1
  velocity_gain: 2.0
formation: {shape: circle, spacing: 3.0, formed_tolerance: 0.1}
record: {every: 10}
expect: {collision_free: true, formed_within: 60, reach_goal_within: 100}
