# A moving obstacle: a 1.5 m disc crosses the open field from the south at 0.8 m/s and
# meets the wedge at x = 20 m (t = 10 s), right on its path to the goal (a kinematic Box2D
# body: it goes on whatever it meets, and touching it counts as a collision). The
# formation's repulsion makes room for it (0.49 m at the closest; the shape error rises
# to 1.29 m) and re-forms behind it. With controller.obstacle_repulsion: 0 the leader
# runs into it at t = 9.63 s (tests/faults_test.cpp).
name: moving_obstacle
time: {dt: 0.01, duration: 60}
goal: {position: [40, 0], tolerance: 0.5}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: f1, position: [-2.5, 2.5]}
  - {name: f2, position: [-2.5, -2.5]}
  - {name: f3, position: [-5, 5]}
  - {name: f4, position: [-5, -5]}
obstacles:
  - {name: crosser, position: [20, -8], radius: 1.5, velocity: [0, 0.8]}
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
controller:
  type: leader_follower
  goal_gain: 0.05
  damping: 0.5
  obstacle_repulsion: 1.0
  obstacle_range: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 50}
