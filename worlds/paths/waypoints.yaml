# Hand-written waypoints round a block: a 4 m x 12 m box stands square across the way to
# the goal, and the goal's pull meets it head on, so the team stalls at its face. Two
# waypoints lead round its north end; the carrot 1.5 m ahead of the leader on the path
# start -> waypoints -> goal draws the team round (docs/paths.md).
name: paths_waypoints
time: {dt: 0.01, duration: 150}
goal: {position: [20, 0], tolerance: 0.5, waypoints: [[6, 8], [14, 8]], lookahead: 1.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: f1, position: [-2, 1.5]}
  - {name: f2, position: [-2, -1.5]}
controller: {type: apf, alpha: 0.1, goal_gain: 0.1, damping: 0.5, obstacle_range: 1.0}
obstacles:
  - {name: block, position: [10, 0], box: [4, 12]}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 150, follower_distance_below: 4}
