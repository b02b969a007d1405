# Communication: consensus over a 3.7 m range (a path graph along a column 3 m apart).
# The leader pulls away as it speeds up and the graph splits at t = 2.1 s: the four behind
# agree among themselves and keep the group's velocity, each dead-reckoning the robots it
# lost for communication.forget seconds. When the leader slows down at the goal they
# catch up and the graph joins again (t = 46.1 s), and the column re-forms.
name: consensus_split
time: {dt: 0.01, duration: 150}
goal: {position: [40, 0], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: r1, position: [-3, 0]}
  - {name: r2, position: [-6, 0]}
  - {name: r3, position: [-9, 0]}
  - {name: r4, position: [-12, 0]}
controller:
  type: consensus
  goal_gain: 0.05
  damping: 0.5
  max_speed: 1.0
  formation_gain: 1.0
  velocity_gain: 2.0
communication: {range: 3.7}
formation: {shape: column, spacing: 3.0, formed_tolerance: 0.25}
record: {every: 10}
# It splits, joins again and the column is formed at the end: without the range it would
# never split; without the rejoin the four behind would not close up on the leader.
expect: {collision_free: true, connected: false, connected_at_end: true, formed_at_end: true,
         reach_goal_within: 60, shape_error_below: 3}
