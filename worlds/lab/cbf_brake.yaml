# Five GRITSbots in a wedge 0.2 m apart drive 2 m to a goal under cbf. The wedge's diagonal
# neighbours are 0.283 m apart, 2.3 cm beyond cbf's safety distance (two control-point
# discs of 0.105 m and the margin of 0.05 m): a barrier tuned for 0.5 m robots (gain 1 s/m^2)
# lets the leader brake at a small fraction of max_accel with its followers so close
# behind, and it coasts 17 cm past the goal, out of its tolerance, before it comes back.
# The default gain, scaled to the robots (docs/safety.md "The gain"), lets it brake as the
# law asks (6 cm past, within the tolerance), and the filter never changes a command.
name: lab_cbf_brake
time: {dt: 0.01, duration: 40}
goal: {position: [2.0, 0.0], tolerance: 0.1}
robot_defaults: {model: {preset: gritsbot}}
robots:
  - {name: leader, position: [0.0, 0.0], heading: 0, leader: true}
  - {name: g1, position: [-0.2, 0.2], heading: 0}
  - {name: g2, position: [-0.2, -0.2], heading: 0}
  - {name: g3, position: [-0.4, 0.4], heading: 0}
  - {name: g4, position: [-0.4, -0.4], heading: 0}
formation: {shape: wedge, spacing: 0.2, formed_tolerance: 0.03}
record: {every: 10}
controller:
  type: leader_follower
  goal_gain: 1
  damping: 1.5
  max_accel: 2
  max_speed: 0.2
  robot_range: 0.08
  robot_repulsion: 0.002
  obstacle_repulsion: 0.002
  obstacle_range: 0.1
  formation_gain: 1
  velocity_gain: 2
  leader_feedback: 0
safety: {type: cbf}
expect: {collision_free: true, reach_goal_within: 30}
