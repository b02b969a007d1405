# leader_follower in an open field: five robots scattered behind the leader form a wedge
# and keep it while the leader drives to the goal (offset keeping, Desai et al.).
name: leader_follower_open
time: {dt: 0.01, duration: 150}
goal: {position: [60, 10], tolerance: 1.0}
robots:
  - {name: leader, position: [10, 10], leader: true}
  - {name: f1, position: [2, 16]}
  - {name: f2, position: [3, 1]}
  - {name: f3, position: [0, 9]}
  - {name: f4, position: [6, 20]}
controller:
  type: leader_follower
  goal_gain: 0.03          # the leader cruises at about goal_gain * distance / damping, under
  damping: 0.6             # max_speed after the first metres, so the followers can catch up
  max_speed: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
formation: {shape: wedge, spacing: 2.0, formed_tolerance: 0.05}
record: {every: 10}
expect: {collision_free: true, formed_within: 30, shape_error_below: 0.05, reach_goal_within: 150}
