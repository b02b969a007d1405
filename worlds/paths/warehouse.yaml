# An aisle route through the warehouse of worlds/maps/warehouse.yaml: three robots in a
# column leave the loading dock, go up the cross aisle and turn west into the aisle
# between the second and third racks, to a pick face deep inside it. The straight line
# crosses the lowest rack: without a path the column stalls against it. With `plan`, the
# leader follows the path planned over the map's cells (docs/paths.md).
# The clearance is given: a column trails along its path, so it needs room for the
# leader and a margin, not the 1.85 m of `auto` (the formation's radius, for a shape that
# may turn anywhere), at which the 4 m aisles are too narrow.
name: paths_warehouse
time: {dt: 0.02, duration: 200}
map: ../maps/warehouse.yaml
goal: {position: [10, 26], tolerance: 0.5}
robot_defaults: {radius: 0.25}
robots:
  - {name: leader, position: [26, 4], leader: true}
  - {name: f1, position: [26, 3]}
  - {name: f2, position: [26, 2]}
controller: {type: leader_follower, goal_gain: 0.03, damping: 0.6, max_speed: 1.0, obstacle_range: 0.5, robot_range: 0.2}
formation: {shape: column, spacing: 0.8}
plan: {type: grid_astar, resolution: 0.1, clearance: 1.0}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 200}
