# A U-shaped trap of 15 discs (radius 1 m, on an arc of 5 m around (30, 25), open toward
# the start) between the formation and the goal: the APF local minimum. random_walk: the stall's
# neighbourhood shows the trap; the leader is steered out of its mouth and round it (the
# side drawn from the seed) until it sees the goal past it; the formation follows it out.
name: trap_random_walk
seed: 1
time: {dt: 0.01, duration: 300}
arena: {min: [0, 5], max: [60, 45]}
goal: {position: [50, 26], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [12, 25], leader: true}
  - {name: f1, position: [9, 27]}
  - {name: f2, position: [9, 23]}
controller:
  type: apf
  alpha: 0.1               # strong mutual attraction keeps the followers with the leader
  goal_gain: 0.1
  beta: 1.0
  rho0: 2.0
  obstacle_repulsion: 0.2
  obstacle_range: 1.5
  damping: 0.5
obstacles:
  - {name: cup0, position: [28.706, 20.17], radius: 1}
  - {name: cup1, position: [30.0, 20.0], radius: 1}
  - {name: cup2, position: [31.294, 20.17], radius: 1}
  - {name: cup3, position: [32.5, 20.67], radius: 1}
  - {name: cup4, position: [33.536, 21.464], radius: 1}
  - {name: cup5, position: [34.33, 22.5], radius: 1}
  - {name: cup6, position: [34.83, 23.706], radius: 1}
  - {name: cup7, position: [35.0, 25.0], radius: 1}
  - {name: cup8, position: [34.83, 26.294], radius: 1}
  - {name: cup9, position: [34.33, 27.5], radius: 1}
  - {name: cup10, position: [33.536, 28.536], radius: 1}
  - {name: cup11, position: [32.5, 29.33], radius: 1}
  - {name: cup12, position: [31.294, 29.83], radius: 1}
  - {name: cup13, position: [30.0, 30.0], radius: 1}
  - {name: cup14, position: [28.706, 29.83], radius: 1}
stall: {speed: 0.02, time: 5, escape: random_walk, walk_distance: 20, walk_time: 20}
record: {every: 10}
expect: {collision_free: true, stalled: true, reach_goal_within: 150}
