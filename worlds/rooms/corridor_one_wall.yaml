# The corridor of corridor.yaml, but both its sides belong to one wall: a C round the
# team's start, its passage 3 m wide. One obstacle is one term at its nearest point, so
# on the passage's centre line the nearest point jumps from side to side and the push
# flips with it (docs/rooms.md "One term per obstacle"): the robots ride the centre line,
# nudged back whenever they stray, and the wedge still passes and re-forms.
name: corridor_one_wall
time: {dt: 0.01, duration: 150}
arena: {min: [0, 0], max: [80, 50]}
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [27, 25], leader: true}
  - {name: follower1, position: [25, 12]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [18, 25]}
obstacles:
  - name: c_wall
    thickness: 0.5
    wall: [[55, 26.75], [35, 26.75], [30, 40], [15, 40], [15, 10], [30, 10], [35, 23.25], [55, 23.25]]
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
record: {every: 10}
controller:
  type: leader_follower
  goal_gain: 0.05
  damping: 0.5
  robot_range: 1.0
  obstacle_repulsion: 1.0
  obstacle_range: 1.0
  max_accel: 2.0
  max_speed: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
  leader_feedback: 1.0
expect: {collision_free: true, reach_goal_within: 90, formed_at_end: true}
