# Communication: as worlds/network/loss_bernoulli.yaml, the same mean loss (0.3 =
# p_good_bad / (p_good_bad + p_bad_good) with loss_bad 1), but in Gilbert-Elliott bursts
# of 5 s on average (1 / p_bad_good steps). Robots that hear nothing for seconds
# dead-reckon stale states: follower1 and follower2 touch at t = 15.2 s, follower2 then
# grazes the lower disc, and after forming the wedge is torn apart again (shape error up
# to 4.9 m, against 0.25 m with independent loss; mean 2.13 m against 0.92 m).
# Same mean loss, other outcome: a reason to model bursts.
name: loss_burst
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
communication: {burst: {p_good_bad: 0.000857142857, p_bad_good: 0.002, loss_bad: 1}}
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
# Three contacts begin (the two above, and follower1 and follower2 again at t = 109 s): the
# bursts cost a few touches, not a pile-up.
expect: {collision_free: false, contacts_at_most: 3, reach_goal_within: 60, formed_within: 60}
