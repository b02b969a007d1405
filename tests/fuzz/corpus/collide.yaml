# Built to collide: robot repulsion is switched off (beta = 0), so nothing keeps
# the robots apart while attraction pulls them together. Its expectation is a
# collision, which shows that the contact check can fail.
name: collide
seed: 1
time: {dt: 0.01, duration: 30}
controller:
  alpha: 0.05
  beta: 0.0
  damping: 0.3
goal: {position: [40, 25], tolerance: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: post, position: [33, 25], radius: 1.5}
expect: {collision_free: false}
