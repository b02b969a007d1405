#include "control_point.hpp"

#include "model.hpp"

namespace formation::detail {

World control_world(const World& world) {
  World w = world;
  for (Robot& r : w.robots) {
    if (!r.model.heading()) continue;
    const double theta = static_cast<float>(r.heading);
    const Vec2 e(std::cos(theta), std::sin(theta));
    const double v = r.velocity.dot(e);
    r.position = control_point(r.model, r.position, theta);
    r.velocity = v * e;  // omega starts at 0
    r.radius = r.control_radius();
  }
  return w;
}

void to_control(const World& world, const State& s, const std::vector<Vec2>& dirs, State& out) {
  out.step = s.step;
  out.time = s.time;
  out.position = s.position;
  out.velocity = s.velocity;
  out.present = s.present;
  out.obstacle_position = s.obstacle_position;
  out.obstacle_present = s.obstacle_present;
  out.heading = s.heading;
  out.speed = s.speed;
  out.angular_velocity = s.angular_velocity;
  out.wheel_left = s.wheel_left;
  out.wheel_right = s.wheel_right;
  for (std::size_t i = 0; i < world.robots.size(); ++i) {
    const RobotModel& m = world.robots[i].model;
    if (!m.heading()) continue;
    const double v = s.speed[i], w = s.angular_velocity[i];
    const Vec2& e = dirs[i];
    const Vec2 ep(-e.y(), e.x());
    out.position[i] = s.position[i] + m.control_point * e;
    out.velocity[i] = v * e + m.control_point * w * ep;
  }
}

}  // namespace formation::detail
