# A GRITSbot running east at full speed (0.2 m/s) is sent to a goal behind it: the turn
# asks for more than its wheels give (12.5 rad/s), so they saturate. wheel_saturation:
# clip. With scale both wheels slow by one factor and the turn keeps its curvature; with
# clip each wheel is cut on its own, the inner one keeps its speed and the turn widens.
# scale arrives at t = 3.84 s, clip at t = 5.41 s (and overshoots the goal's height by
# 3 cm more): cli.wheels_clip_is_slower runs wheels_scale.yaml with clip and sees its
# expect fail. The law ignores obstacles (beta 0): only the wheels shape the path.
name: wheels_clip
time: {dt: 0.01, duration: 20}
goal: {position: [-0.5, 0.4], tolerance: 0.05}
controller: {type: apf, goal_gain: 3, damping: 0.5, max_accel: 3, beta: 0, obstacle_repulsion: 0}
robot_defaults:
  model: {preset: gritsbot, wheel_saturation: clip, max_linear_accel: 3, max_angular_accel: 40, max_wheel_accel: 500}
robots:
  - {name: g, position: [0, 0], velocity: [0.2, 0], leader: true}
expect: {collision_free: true, touch_goal_within: 5.6}   # the arrival time; it drives on past
