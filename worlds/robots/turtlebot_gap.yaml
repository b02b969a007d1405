# Four TurtleBot3 Burgers (differential drive, turtlebot3_burger preset) in a wedge 0.45 m
# apart, under leader_follower, through a 0.6 m gap between two posts: the wedge (0.9 m
# wide) narrows to pass and re-forms behind the gap.
name: turtlebot_gap
time: {dt: 0.01, duration: 120}
arena: {min: [0, 0], max: [8, 5]}
goal: {position: [7, 2.5], tolerance: 0.15}
robot_defaults: {model: {preset: turtlebot3_burger}}
robots:
  - {name: leader, position: [2.0, 2.5], heading: 0, leader: true}
  - {name: tb1, position: [1.4, 3.1], heading: 0}
  - {name: tb2, position: [1.4, 1.9], heading: 0}
  - {name: tb3, position: [0.8, 3.5], heading: -20}
obstacles:
  - {name: upper, position: [4.2, 3.2], radius: 0.4}   # centres 1.4 m apart: a 0.6 m gap
  - {name: lower, position: [4.2, 1.8], radius: 0.4}
formation: {shape: wedge, spacing: 0.45, formed_tolerance: 0.05}
record: {every: 10}
controller:
  type: leader_follower
  goal_gain: 0.2
  damping: 1.0
  robot_range: 0.15
  robot_repulsion: 0.005
  obstacle_repulsion: 0.002
  obstacle_range: 0.12
  max_accel: 0.5
  max_speed: 0.18
  formation_gain: 1.0
  velocity_gain: 2.0
  leader_feedback: 3.0
expect: {collision_free: true, reach_goal_within: 60, formed_within: 50}
