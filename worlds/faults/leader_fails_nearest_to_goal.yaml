# Succession: the leader stops dead half-way (t = 25 s, past the gap) and stays, a body in
# the way; leadership.succession: nearest_to_goal says who leads the three left.
name: leader_fails_nearest_to_goal
time: {dt: 0.01, duration: 150}
arena: {min: [0, 0], max: [80, 50]}
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower3, position: [10, 25]}   # next in order after the leader: the one at the back
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
obstacles:
  - {name: upper, position: [42, 29.5], radius: 3}   # a 3 m gap on the way
  - {name: lower, position: [42, 20.5], radius: 3}
  - {name: rock, position: [56, 23], radius: 2}
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
record: {every: 10}
controller:
  type: leader_follower
  goal_gain: 0.05          # alpha_g, 1/s^2
  damping: 0.5             # k_d, 1/s
  robot_range: 2.0         # m (clearance)
  obstacle_repulsion: 0.6  # beta_o
  obstacle_range: 1.5      # m (clearance)
  max_accel: 2.0
  max_speed: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
  leader_feedback: 1.0

leadership: {succession: nearest_to_goal}
events:
  - {at: 25, fail: leader, mode: stop}
# follower1, the nearest to the goal at t = 25 s, takes over: next_in_order would pick
# follower3. The new leader then takes the team to the goal.
expect: {collision_free: true, recovered_within: 40, leader_after: follower1, reach_goal_within: 90}
