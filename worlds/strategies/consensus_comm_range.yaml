# consensus with a 4.5 m communication range: the robots start on a line 4 m apart, so
# each hears only its neighbours (a path graph from the leader), yet they agree on the
# formation's origin and close up into a column 3 m apart; on a path graph agreement is
# slow, so the column forms only after the leader has stopped at the goal.
name: consensus_comm_range
time: {dt: 0.01, duration: 120}
goal: {position: [40, 0], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: r1, position: [-4, 0]}
  - {name: r2, position: [-8, 0]}
  - {name: r3, position: [-12, 0]}
  - {name: r4, position: [-16, 0]}
controller:
  type: consensus
  goal_gain: 0.05
  damping: 0.5
  max_speed: 1.0
  comm_range: 4.5
  formation_gain: 1.0
  velocity_gain: 2.0
formation: {shape: column, spacing: 3.0, formed_tolerance: 0.1}
record: {every: 10}
# The column forms at t = 72 s, after the leader stopped at t = 53 s: with every robot
# hearing every other (comm_range ignored) it would form long before.
expect: {collision_free: true, formed_within: 90, formed_after: 55, reach_goal_within: 120}
