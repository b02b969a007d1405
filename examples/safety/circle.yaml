# RVO2's Circle, at 20 robots: each starts near a circle of 10 m (off it by up to 0.2 m and
# 0.03 rad, which breaks the symmetry that would deadlock a perfect ring, as RVO2's example
# perturbs its preferred velocities) and drives straight for the point opposite (controller.type traffic, examples/safety/traffic.cpp: nobody avoids
# anybody). Without a filter they pile up in the middle; under cbf or orca none touches.
#   formation run --plugin build/examples/safety/libtraffic.so examples/safety/circle.yaml
#   ... --set safety.type=orca      ... --set safety.type=none (the negative control: contacts)
name: circle
time: {dt: 0.02, duration: 100}
controller: {type: traffic, cross_gain: 0.5, damping: 1.0, max_speed: 0.5, max_accel: 4.0}
goal: {position: [-10, 0], tolerance: 0.5}
robot_defaults: {radius: 0.5}
robots:
  - {name: cross0, position: [10.016, -0.157], leader: true}
  - {name: cross1, position: [9.574, 3.028]}
  - {name: cross2, position: [7.906, 5.836]}
  - {name: cross3, position: [6.194, 8.022]}
  - {name: cross4, position: [3.193, 9.364]}
  - {name: cross5, position: [-0.297, 9.984]}
  - {name: cross6, position: [-3.278, 9.437]}
  - {name: cross7, position: [-5.862, 7.928]}
  - {name: cross8, position: [-8.257, 5.898]}
  - {name: cross9, position: [-9.607, 3.107]}
  - {name: cross10, position: [-9.825, -0.101]}
  - {name: cross11, position: [-9.496, -3.249]}
  - {name: cross12, position: [-8.007, -5.673]}
  - {name: cross13, position: [-5.693, -8.208]}
  - {name: cross14, position: [-3.010, -9.695]}
  - {name: cross15, position: [0.131, -10.168]}
  - {name: cross16, position: [3.067, -9.645]}
  - {name: cross17, position: [5.953, -8.251]}
  - {name: cross18, position: [8.089, -5.601]}
  - {name: cross19, position: [9.334, -3.260]}
safety: {type: cbf}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 90}
