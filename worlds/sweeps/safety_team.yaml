# A wedge of seven whose followers start at random places (the seed draws them) and cut
# across each other to their slots, with the law's repulsion off: without a safety filter
# they touch (the control: --set safety.type=none fails collision_free for most seeds);
# under cbf, as written, they do not. The sweep safety_filters.yaml runs all three filters.
name: safety_team
time: {dt: 0.02, duration: 60}
goal: {position: [30, 0], tolerance: 0.5}
controller: {type: leader_follower, robot_repulsion: 0, obstacle_repulsion: 0, max_speed: 1.0, max_accel: 2.0,
             goal_gain: 0.1, damping: 0.8}
formation: {shape: wedge, spacing: 1.5, formed_tolerance: 0.3}
robot_defaults: {radius: 0.25}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {generate: random, name: f, count: 6, region: {min: [-6, -4], max: [0, 4]}, min_separation: 0.8}
safety: {type: cbf}   # the sweep varies it: none, cbf, orca
expect: {collision_free: true, reach_goal_within: 60, formed_at_end: true}
