# Five GRITSbots asked for a wedge 0.14 m apart. A GRITSbot's control-point disc (radius
# 0.055 m, control point 0.05 m ahead) is 0.105 m across each side, so two need 0.21 m;
# the wedge's diagonal neighbours are 0.14 * sqrt(2) = 0.198 m apart, and the loader warns
# at the formation's line (at spacing 0.15 m they are 0.212 m apart, and it does not). The
# run goes ahead as written: the team never forms.
name: lab_tight_wedge
time: {dt: 0.01, duration: 30}
goal: {position: [1.0, 0.0], tolerance: 0.1}
robot_defaults: {model: {preset: gritsbot}}
robots:
  - {name: leader, position: [0.0, 0.0], heading: 0, leader: true}
  - {name: g1, position: [-0.3, 0.3], heading: 0}
  - {name: g2, position: [-0.3, -0.3], heading: 0}
  - {name: g3, position: [-0.6, 0.6], heading: 0}
  - {name: g4, position: [-0.6, -0.6], heading: 0}
formation: {shape: wedge, spacing: 0.14, formed_tolerance: 0.03}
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
