# A world for the `pursuit` plug-in (examples/custom_controller): the paper's scene, a
# wedge of four robots through the gap between two discs. Run it with
#   formation run --plugin build-example/libpursuit.so examples/custom_controller/pursuit.yaml
name: pursuit
time: {dt: 0.01, duration: 120}
arena: {min: [0, 0], max: [80, 50]}
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: upper, position: [42, 29.5], radius: 3}
  - {name: lower, position: [42, 20.5], radius: 3}
formation: {shape: wedge, spacing: 2.5}
record: {every: 10}
controller:
  type: pursuit
  pursuit_gain: 0.8   # 1/s^2, the plug-in's own key
  slot_damping: 1.5   # 1/s
  goal_gain: 0.05     # shared keys (docs/model.md) still apply
  damping: 0.5
  obstacle_repulsion: 1.0  # at 0.6 follower3 grazes the upper disc
  obstacle_range: 1.5
expect: {collision_free: true, reach_goal_within: 100, formed_within: 80}
