# A deadlock the filter causes (docs/safety.md): the leader's law (apf with no repulsion:
# the goal's pull alone) points straight through a pillar at the goal. Without a filter
# the leader runs into it and slides round it to the goal (a contact: the negative
# control, cli.safety_deadlock_none). Under cbf the pillar's row is exactly opposite
# the pull, so the leader stops in front of it, on the boundary of the safe set, and
# stays: stall detection reports it like any other stall.
name: deadlock_cbf
time: {dt: 0.01, duration: 40}
controller: {type: apf, alpha: 0, beta: 0, obstacle_repulsion: 0, goal_gain: 0.5, damping: 1.0, max_speed: 1.5,
             max_accel: 2.0}
goal: {position: [20, 0], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
obstacles:
  - {name: pillar, position: [10, 0], radius: 1}
safety: {type: cbf}
record: {every: 10}
expect: {collision_free: true, stalled: true, goal_distance_below: 12}
