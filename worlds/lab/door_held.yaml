# Five GRITSbots in a 6 m x 4 m lab leave by a 0.8 m door in its east wall in a wedge
# 0.3 m apart. The wedge is 1.2 m wide, the door 0.8 m: the leader and the inner pair
# pass, and the outer pair's slots pull them against the wall on either side of the
# door, where they stay. The stall detector watches every follower: the two held ones
# are named (events.csv, summary.json's robot_stalls, the printed summary).
name: lab_door_held
time: {dt: 0.01, duration: 60}
goal: {position: [4.0, 0.0], tolerance: 0.1}
robot_defaults: {model: {preset: gritsbot}}
robots:
  - {name: leader, position: [1.8, 0.0], heading: 0, leader: true}
  - {name: g1, position: [1.5, 0.3], heading: 0}
  - {name: g2, position: [1.5, -0.3], heading: 0}
  - {name: g3, position: [1.2, 0.6], heading: 0}
  - {name: g4, position: [1.2, -0.6], heading: 0}
obstacles:
  - {name: lab, thickness: 0.05, wall: [[3, 0.4], [3, 2], [-3, 2], [-3, -2], [3, -2], [3, -0.4]]}
formation: {shape: wedge, spacing: 0.3, formed_tolerance: 0.03}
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
  leader_feedback: 0
expect: {collision_free: true}
