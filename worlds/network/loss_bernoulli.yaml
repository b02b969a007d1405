# Communication: the paper's scene under consensus (worlds/compare/consensus.yaml), every
# message lost with probability 0.3, independently. At 100 messages a second, and with
# each receiver dead-reckoning what it missed, the run is all but the lossless one:
# the wedge forms at t = 34.7 s (34.72 s without loss) and nothing touches.
# worlds/network/loss_burst.yaml loses the same share of messages in bursts.
name: loss_bernoulli
seed: 1
time: {dt: 0.01, duration: 150}
arena: {min: [0, 0], max: [80, 50]}
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: upper, position: [42, 29.5], radius: 3}   # a 3 m gap on the way
  - {name: lower, position: [42, 20.5], radius: 3}
  - {name: rock, position: [56, 23], radius: 2}
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
record: {every: 10}
communication: {loss: 0.3}
controller:
  type: consensus
  goal_gain: 0.05          # alpha_g, 1/s^2
  damping: 0.5             # k_d, 1/s
  robot_range: 2.0         # m (clearance)
  obstacle_repulsion: 0.6  # beta_o
  obstacle_range: 1.5      # m (clearance)
  max_accel: 2.0
  max_speed: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
expect: {collision_free: true, reach_goal_within: 60, formed_within: 40, shape_error_below: 0.3}
