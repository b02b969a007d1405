#pragma once
// Robot models (docs/robots.md): how a robot turns the controller's command into motion.
// One file per model and a registry, as the strategies have. The step asks a robot's
// model for what to set on its Box2D body, and, after Box2D's step, for the motion it
// reads back; strategies never learn which model runs (they see control points).

#include <formation/simulation.hpp>
#include <formation/world.hpp>

namespace formation::detail {

/// The motion a robot keeps between steps (State's heading fields for robot i).
struct Motion {
  double theta = 0;        ///< heading, rad
  double v = 0;            ///< forward speed, m/s
  double omega = 0;        ///< yaw rate, rad/s
  double wheel_left = 0;   ///< rad/s (differential_drive)
  double wheel_right = 0;  ///< rad/s (differential_drive)
  Vec2 e = Vec2(1, 0);     ///< (cos theta, sin theta), computed once a step
};

/// What the step sets on a body: a force, or its linear and angular velocity.
struct Actuation {
  bool set_velocity = false;
  Vec2 force = Vec2::Zero();   ///< N (set_velocity false)
  Vec2 linear = Vec2::Zero();  ///< m/s (set_velocity true)
  double angular = 0;          ///< rad/s (set_velocity true)
};

class Model {
 public:
  virtual ~Model() = default;
  /// From the command u (m/s^2; for a heading model its control point's acceleration)
  /// and the motion at the step's start: what to set on the body, over a step of h s.
  /// Updates the wheel speeds in m, and counts each limit that binds into `sat`.
  virtual Actuation actuate(const Robot& r, Motion& m, const Vec2& u, double h, Saturation& sat) const = 0;
  /// After Box2D's step: the motion from the body's velocity (m/s), angle (rad) and
  /// angular velocity (rad/s). m.theta still holds the heading the step started from.
  virtual void read_back(Motion& m, const Vec2& velocity, double angle, double angular) const = 0;
};

/// The model of each type (a registry: one object per type, stateless).
const Model& model_of(ModelType t);

/// The control point xi = p + d e of a robot at p with heading theta, m.
inline Vec2 control_point(const RobotModel& model, const Vec2& p, double theta) {
  return p + model.control_point * Vec2(std::cos(theta), std::sin(theta));
}
/// Its velocity, v e + d omega e_perp, m/s.
inline Vec2 control_velocity(const RobotModel& model, const Motion& m) {
  const Vec2 e(std::cos(m.theta), std::sin(m.theta)), ep(-std::sin(m.theta), std::cos(m.theta));
  return m.v * e + model.control_point * m.omega * ep;
}

namespace models {
const Model& double_integrator();
const Model& unicycle();
const Model& differential_drive();
/// docs/robots.md steps 1-2, shared by both heading models: the control point's acceleration
/// u as forward and angular rates, limited, into (v', omega').
void unicycle_speeds(const RobotModel& model, const Motion& m, const Vec2& u, double h, Saturation& sat, double& v,
                     double& omega);
/// Step 4: the body's velocities for speeds (v, omega) along the heading e.
Actuation drive(const Vec2& e, double v, double omega);
/// Step 5 for both heading models.
void read_heading_back(Motion& m, const Vec2& velocity, double angle, double angular);
}  // namespace models

}  // namespace formation::detail
