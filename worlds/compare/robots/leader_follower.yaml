# leader_follower on six Robotarium GRITSbots (differential drive, gritsbot preset) in a 3.2 m x 2 m arena:
# the team forms a wedge 0.25 m apart about the control points and drives past a post to the goal.
name: robotarium_leader_follower
time: {dt: 0.01, duration: 90}
arena: {min: [-1.6, -1.0], max: [1.6, 1.0]}
goal: {position: [1.1, 0.0], tolerance: 0.1}
robot_defaults: {model: {preset: gritsbot}}
robots:
  - {name: leader, position: [-0.9, 0.0], heading: 0, leader: true}
  - {name: g1, position: [-1.2, 0.3], heading: -30}
  - {name: g2, position: [-1.1, -0.3], heading: 30}
  - {name: g3, position: [-1.45, 0.45], heading: 0}
  - {name: g4, position: [-1.35, -0.55], heading: 90}
  - {name: g5, position: [-1.5, 0.8], heading: -45}
obstacles:
  - {name: post, position: [0.1, -0.3], radius: 0.08}
formation: {shape: wedge, spacing: 0.25, formed_tolerance: 0.03}
record: {every: 10}
controller:
  type: leader_follower
  goal_gain: 0.5
  damping: 1.5
  robot_range: 0.08
  robot_repulsion: 0.002
  obstacle_repulsion: 0.002
  obstacle_range: 0.1
  max_accel: 0.5
  max_speed: 0.15
  formation_gain: 1.0
  velocity_gain: 2.0
  leader_feedback: 5.0
expect: {collision_free: true, reach_goal_within: 60, formed_within: 60}
