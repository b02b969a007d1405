# For cli.threads_same_bytes: 120 robots holding a wedge under leader_follower, around
# two obstacles. Above kThreadedRobots, so its run splits the controller's, the shape
# error's and the clearances' loops over the threads; formation.csv must not change.
name: threads_formation
time: {dt: 0.01, duration: 2}
goal: {position: [60, 0], tolerance: 1}
controller: {type: leader_follower, goal_gain: 0.5, obstacle_range: 1.5, obstacle_repulsion: 0.6}
robots:
  - {name: lead, position: [5, 0], leader: true}
  - {generate: grid, name: f, origin: [-40, -9], rows: 7, cols: 17, spacing: 2.5}
obstacles:
  - {name: rock, position: [10, 3], radius: 2}
  - {name: stone, position: [-20, 12], radius: 1.5}
formation: {shape: wedge, spacing: 2}
