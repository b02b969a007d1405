// differential_drive: a unicycle through two wheels (docs/robots.md step 3): each wheel
// within max_wheel_accel of its last speed, then within max_wheel_speed by `scale`
// (one factor for both: the curvature is kept) or `clip` (each on its own).
#include "model.hpp"

#include <algorithm>
#include <cmath>

namespace formation::detail::models {
namespace {

class DifferentialDrive final : public Model {
 public:
  Actuation actuate(const Robot& r, Motion& m, const Vec2& u, double h, Saturation& sat) const override {
    const RobotModel& k = r.model;
    double v = 0, omega = 0;
    unicycle_speeds(k, m, u, h, sat, v, omega);
    double w_r = (v + omega * k.wheel_base / 2) / k.wheel_radius;
    double w_l = (v - omega * k.wheel_base / 2) / k.wheel_radius;
    const double step = h * k.max_wheel_accel;
    auto near_last = [&](double w, double last) {
      if (std::abs(w - last) <= step) return w;
      ++sat.wheel_accel;
      return std::clamp(w, last - step, last + step);
    };
    w_r = near_last(w_r, m.wheel_right);
    w_l = near_last(w_l, m.wheel_left);
    const double top = std::max(std::abs(w_l), std::abs(w_r));
    if (top > k.max_wheel_speed) {
      ++sat.wheel_speed;
      if (k.wheel_saturation == WheelSaturation::Scale) {
        const double f = top / k.max_wheel_speed;
        w_r /= f;
        w_l /= f;
      } else {
        w_r = std::clamp(w_r, -k.max_wheel_speed, k.max_wheel_speed);
        w_l = std::clamp(w_l, -k.max_wheel_speed, k.max_wheel_speed);
      }
    }
    m.wheel_right = w_r;
    m.wheel_left = w_l;
    v = k.wheel_radius * (w_r + w_l) / 2;
    omega = k.wheel_radius * (w_r - w_l) / k.wheel_base;
    return drive(m.e, v, omega);
  }
  void read_back(Motion& m, const Vec2& velocity, double angle, double angular) const override {
    read_heading_back(m, velocity, angle, angular);
  }
};

}  // namespace

const Model& differential_drive() {
  static const DifferentialDrive m;
  return m;
}

}  // namespace formation::detail::models
