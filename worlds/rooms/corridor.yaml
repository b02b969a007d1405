# A corridor 3 m wide between two walls, each a polyline with a funnel at its mouth:
# a wedge of four (leader_follower) squeezes into a file to pass and re-forms beyond.
# Each wall is one obstacle, one term at its nearest point however long (docs/rooms.md).
name: corridor
time: {dt: 0.01, duration: 150}
arena: {min: [0, 0], max: [80, 50], walls: true}
goal: {position: [70, 25], tolerance: 1.0}
robot_defaults: {radius: 0.5, mass: 1.0}
robots:
  - {name: leader, position: [25, 25], leader: true}
  - {name: follower1, position: [25, 10]}
  - {name: follower2, position: [25, 30]}
  - {name: follower3, position: [10, 25]}
obstacles:
  - {name: north, wall: [[30, 45], [35, 26.75], [55, 26.75]], thickness: 0.5}
  - {name: south, wall: [[30, 5], [35, 23.25], [55, 23.25]], thickness: 0.5}
formation: {shape: wedge, spacing: 2.5, formed_tolerance: 0.25}
record: {every: 10}
controller:
  type: leader_follower
  goal_gain: 0.05
  damping: 0.5
  robot_range: 1.0
  obstacle_repulsion: 1.0
  obstacle_range: 1.0
  max_accel: 2.0
  max_speed: 2.0
  formation_gain: 1.0
  velocity_gain: 2.0
  leader_feedback: 1.0
expect: {collision_free: true, reach_goal_within: 90, formed_at_end: true}
