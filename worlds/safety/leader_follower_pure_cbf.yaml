# worlds/strategies/leader_follower_pure.yaml (pure leader-following on the paper's scene,
# whose follower1 touches the upper disc: expect collision_free false there) under the cbf
# safety filter (docs/safety.md): the same law, collision-free.
name: leader_follower_pure_cbf
time: {dt: 0.01, duration: 100}
arena: {min: [0, 0], max: [80, 50]}
goal: {position: [70, 25], tolerance: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: upper, position: [42, 29.5], radius: 3}
  - {name: lower, position: [42, 20.5], radius: 3}
  - {name: rock, position: [56, 23], radius: 2}
controller:
  type: leader_follower
  goal_gain: 0.05
  damping: 0.5
  robot_range: 2.0
  obstacle_repulsion: 0.6
  obstacle_range: 1.5
  leader_feedback: 0
formation: {shape: wedge, spacing: 2.5}
record: {every: 10}
safety: {type: cbf}
expect: {collision_free: true, reach_goal_within: 60}
