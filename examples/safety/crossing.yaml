# A wedge of four on its way to the goal, and four robots crossing its path (controller.type
# traffic, examples/safety/traffic.cpp): the team follows its leader purely, the crossing
# robots drive for the point opposite their start about (20, 0), and nobody avoids
# anybody. Without a filter they collide; under cbf or orca none touches. (The crossing
# robots hold slots of the wedge too, as every robot of a world does: the shape's metrics
# are not this world's test.)
#   formation run --plugin build/examples/safety/libtraffic.so examples/safety/crossing.yaml
name: crossing
time: {dt: 0.02, duration: 80}
controller: {type: traffic, center_x: 20, center_y: 0, cross_gain: 0.3, slot_gain: 1.0, goal_gain: 0.3,
             damping: 1.0, max_speed: 0.8, max_accel: 4.0}
goal: {position: [40, 0], tolerance: 0.5}
robot_defaults: {radius: 0.4}
robots:
  - {name: leader, position: [2, 0], leader: true}
  - {name: f1, position: [0, 1.5]}
  - {name: f2, position: [0, -1.5]}
  - {name: f3, position: [-2, 3]}
  - {name: cross0, position: [19, 12]}
  - {name: cross1, position: [21, -12]}
  - {name: cross2, position: [17.5, 13]}
  - {name: cross3, position: [22.5, -13]}
formation: {shape: wedge, spacing: 1.5, formed_tolerance: 0.3}
safety: {type: cbf}
record: {every: 10}
expect: {collision_free: true, reach_goal_within: 80}
