# The paper's scene (worlds/paper.yaml) with a wall for its two discs: a wall across the
# field at x = 42 with a door 5 m wide on the line to the goal, then the rock. With flat
# faces the paper's 3 m gap holds the followers (no curve leads them in), so the door is
# wider. Same law, same gains.
name: paper_wall
seed: 1
time: {dt: 0.01, duration: 150, stop_at_goal: false}
arena: {min: [0, 0], max: [80, 50]}
controller:
  type: apf
  alpha: 0.02               # inter-robot attraction alpha_r, 1/s^2
  goal_gain: 0.1            # leader-to-goal attraction alpha_g, 1/s^2
  beta: 1.0                 # inter-robot repulsion beta_r
  rho0: 3.0                 # inter-robot influence range rho0_r (clearance), m
  obstacle_repulsion: 0.2   # beta_o
  obstacle_range: 1.5       # rho0_o (clearance), m
  sigma: 1.0                # goal-distance exponent of eq 0.13
  damping: 0.3              # k_d, 1/s (not in the paper; 0 never settles)
  max_accel: 2.0            # m/s^2
  max_speed: 2.0            # m/s
  obstacle_force: paper     # eq 0.14 as printed
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: wall_south, thickness: 0.4, wall: [[42, 5], [42, 22.5]]}
  - {name: wall_north, thickness: 0.4, wall: [[42, 27.5], [42, 45]]}
  - {name: rock, position: [56, 23], radius: 2}     # just below the straight line
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 120}
