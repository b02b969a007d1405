# A swarm: 99 followers in a grid behind one leader cross a field of 20 random
# obstacles. The renderer's benchmark scene (1280x720, 100 robots with trails) and
# a sample for frames and videos:
#   formation run worlds/swarm.yaml --frames out/swarm --frame-every 20
# Every robot attracts every other (docs/model.md), so the leader is one pull among a
# hundred: the swarm stretches out behind it and follows slowly, collision-free.
name: swarm
seed: 11
time: {dt: 0.01, duration: 200}
arena: {min: [0, 0], max: [100, 60]}
controller:
  robot_attraction: 0.001
  goal_gain: 1.0
  robot_repulsion: 0.3
  robot_range: 1.2
  obstacle_repulsion: 0.3
  obstacle_range: 2.0
  damping: 0.1
  max_accel: 2.0
  max_speed: 1.5
goal: {position: [92, 30], tolerance: 2.0}
robot_defaults: {radius: 0.35, mass: 1.0}
robots:
  - {name: leader, position: [21, 30], leader: true}
  - {generate: grid, name: f, origin: [3, 22.5], rows: 9, cols: 11, spacing: 1.5}
obstacles:
  - {generate: random, name: rock, region: {min: [32, 6], max: [78, 54]}, count: 20, radius: 1.8, min_separation: 4}
record: {every: 20}
# The leader ends near the goal (4.8 m) and the last follower 56 m behind it: a swarm that
# stood still would end 71 m from the goal and 89 m from its leader.
expect: {collision_free: true, goal_distance_below: 8, follower_distance_below: 70}
