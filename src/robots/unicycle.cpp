// unicycle: drives along its heading and turns; the command is its control point's
// acceleration, through the dynamic extension of docs/robots.md (steps 1, 2, 4, 5).
#include "model.hpp"

#include <algorithm>
#include <cmath>

namespace formation::detail::models {

void unicycle_speeds(const RobotModel& k, const Motion& m, const Vec2& u, double h, Saturation& sat, double& v,
                     double& omega) {
  const double c = m.e.x(), s = m.e.y();
  // 1. The control point's acceleration as forward and sideways parts.
  const double a_f = c * u.x() + s * u.y();
  const double a_l = -s * u.x() + c * u.y();
  double v_dot = a_f + k.control_point * m.omega * m.omega;
  double omega_dot = (a_l - m.v * m.omega) / k.control_point;
  // 2. The limits, in this order: accelerations, then speeds.
  if (std::abs(v_dot) > k.max_linear_accel) {
    v_dot = std::clamp(v_dot, -k.max_linear_accel, k.max_linear_accel);
    ++sat.linear_accel;
  }
  if (std::abs(omega_dot) > k.max_angular_accel) {
    omega_dot = std::clamp(omega_dot, -k.max_angular_accel, k.max_angular_accel);
    ++sat.angular_accel;
  }
  const double v_min = k.reverse ? -k.max_speed : 0.0;
  v = m.v + h * v_dot;
  if (v > k.max_speed || v < v_min) {
    v = std::clamp(v, v_min, k.max_speed);
    ++sat.speed;
  }
  omega = m.omega + h * omega_dot;
  if (std::abs(omega) > k.max_angular_speed) {
    omega = std::clamp(omega, -k.max_angular_speed, k.max_angular_speed);
    ++sat.angular_speed;
  }
}

Actuation drive(const Vec2& e, double v, double omega) {
  Actuation a;
  a.set_velocity = true;
  a.linear = v * e;
  a.angular = omega;
  return a;
}

void read_heading_back(Motion& m, const Vec2& velocity, double angle, double angular) {
  // 5. The forward part of the body's velocity along the heading the step started with:
  // without a contact the speed set; a contact's sideways push is dropped (no slip).
  m.v = velocity.dot(m.e);
  m.omega = angular;
  m.theta = angle;
}

namespace {

class Unicycle final : public Model {
 public:
  Actuation actuate(const Robot& r, Motion& m, const Vec2& u, double h, Saturation& sat) const override {
    double v = 0, omega = 0;
    unicycle_speeds(r.model, m, u, h, sat, v, omega);
    return drive(m.e, v, omega);
  }
  void read_back(Motion& m, const Vec2& velocity, double angle, double angular) const override {
    read_heading_back(m, velocity, angle, angular);
  }
};

}  // namespace

const Model& unicycle() {
  static const Unicycle m;
  return m;
}

}  // namespace formation::detail::models
