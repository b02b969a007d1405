# Communication: leader_follower over a chain of messages. Each follower hears only the
# robot ahead of it, so the leader's state reaches robot k relayed k hops, k - 1 steps
# old (each message carries what its sender knew the step before). The column stretches
# as the leader's state ages down the chain, robot k tracking a leader (k - 1) dt v behind
# where it is while the column cruises at 1 m/s, and the shape error peaks at 0.186 m.
# A relay one step off (passing on what the sender knew at the sending step, read from a
# slot not yet written) ages the state two steps a hop, and the peak is 0.248 m: the
# shape_error_below of 0.21 fails it. With every follower hearing the leader directly
# (a star, no relay) the peak is 0.137 m.
name: relay_chain
time: {dt: 0.05, duration: 60}
goal: {position: [40, 0], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: r1, position: [-3, 0]}
  - {name: r2, position: [-6, 0]}
  - {name: r3, position: [-9, 0]}
  - {name: r4, position: [-12, 0]}
  - {name: r5, position: [-15, 0]}
controller: {type: leader_follower, goal_gain: 0.1, damping: 0.8, max_speed: 1.0}
communication: {edges: [[leader, r1], [r1, r2], [r2, r3], [r3, r4], [r4, r5]]}
formation: {shape: column, spacing: 3, formed_tolerance: 0.05}
expect: {collision_free: true, reach_goal_within: 55, formed_at_end: true, shape_error_below: 0.21}
