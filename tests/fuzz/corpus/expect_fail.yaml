# The colliding world with the opposite expectation: `formation check` must fail it.
name: expect_fail
time: {dt: 0.01, duration: 30}
controller: {alpha: 0.05, beta: 0.0, damping: 0.3}
goal: {position: [40, 25], tolerance: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: post, position: [33, 25], radius: 1.5}
expect: {collision_free: true}
