# A door in a long wall. The goal lies straight across a 40 m wall whose 8 m door is 9 m
# to the north. Without a path every strategy drives the wedge against the wall, where the
# goal's pull and the wall's push cancel, and it stalls there. With `plan`, the leader
# follows the path planned through the door, and the wedge, 6.7 m across at most (the
# planner's clearance `auto`), passes whole (docs/paths.md).
# tests/paths_test.cpp runs it under each of the six laws, with and without the plan.
name: paths_door
time: {dt: 0.02, duration: 200}
goal: {position: [12, 0], tolerance: 1.0}
robots:
  - {name: leader, position: [-10, 0], leader: true}
  - {name: f1, position: [-12, 2]}
  - {name: f2, position: [-12, -2]}
controller: {type: leader_follower, goal_gain: 0.03, damping: 0.6}
obstacles:
  - {name: south, thickness: 0.4, wall: [[0, -20], [0, 5]]}
  - {name: north, thickness: 0.4, wall: [[0, 13], [0, 20]]}
formation: {shape: wedge, spacing: 2.0}
plan: {type: grid_astar, resolution: 0.1, clearance: auto}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 200}
