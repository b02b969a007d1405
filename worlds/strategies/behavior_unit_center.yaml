# behavior (motor schemas) under unit_center: every robot moves to the goal and keeps
# its slot about the group's centroid, with no leader to follow; they pass two discs.
name: behavior_unit_center
time: {dt: 0.01, duration: 80}
goal: {position: [40, 0], tolerance: 1.0}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: r1, position: [-2, 3]}
  - {name: r2, position: [-2, -3]}
  - {name: r3, position: [-5, 0]}
obstacles:
  - {name: a, position: [20, 5], radius: 2}
  - {name: b, position: [22, -5], radius: 2}
controller:
  type: behavior
  reference: unit_center
  max_speed: 1.5
  goal_weight: 0.6
  formation_weight: 1.0
  dead_zone: 0.05
  control_zone: 1.0
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.3}
record: {every: 10}
expect: {collision_free: true, formed_within: 20, touch_goal_within: 80}   # the arrival; it ends 2.2 m off
