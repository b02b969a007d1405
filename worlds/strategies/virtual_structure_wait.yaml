# virtual_structure with leader feedback: one robot starts 30 m behind the others, and
# the virtual body waits for it (c_dot = w / (1 + k_f e)); the shape forms on the way.
name: virtual_structure_wait
time: {dt: 0.01, duration: 120}
goal: {position: [60, 0], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: f1, position: [-2, 2]}
  - {name: f2, position: [-2, -2]}
  - {name: late, position: [-34, 4]}
controller:
  type: virtual_structure
  goal_gain: 0.05
  damping: 0.5
  max_speed: 2.0
  structure_speed: 1.0
  leader_feedback: 2.0
formation: {shape: wedge, spacing: 2.0}
record: {every: 10}
expect: {collision_free: true, formed_within: 40, reach_goal_within: 110}
