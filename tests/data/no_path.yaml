# A goal behind a sealed wall: the planner finds no path, and the loader says so at plan.
goal: {position: [10, 0]}
arena: {min: [-20, -20], max: [20, 20]}
robots:
  - {name: L, position: [-5, 0], leader: true}
obstacles:
  - {name: wall, thickness: 0.4, wall: [[0, -20], [0, 20]]}
plan: {type: grid_astar, resolution: 0.2}
