#include "pursuit.hpp"

#include <formation/plugin.hpp>

#include <memory>
#include <vector>

namespace pursuit {
namespace {

using formation::Vec2;

class Pursuit final : public formation::CustomController {
 public:
  explicit Pursuit(const formation::World& w)
      : gain_(w.controller.params.number("pursuit_gain")), damping_(w.controller.params.number("slot_damping")) {}

  void compute(const formation::ControlView& view, std::vector<Vec2>& u) override {
    const formation::World& w = view.world();
    const formation::State& s = view.state();
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      if (!view.member(i)) continue;
      const Vec2& p = s.position[i];
      const Vec2& v = s.velocity[i];
      if (view.leads(i))
        u[i] = w.controller.goal_gain * (view.goal() - p) - w.controller.damping * v;
      else  // the slot r_i = p_L + R(theta) d_i, and the leader's velocity
        u[i] = gain_ * (view.reference().slots[i] - p) + damping_ * (view.leader_velocity() - v);
      u[i] += view.avoidance(i);  // repulsion from the robots and obstacles it senses
    }
    // The library then limits every u_i to max_accel and max_speed.
  }

 private:
  double gain_, damping_;
};

}  // namespace

void register_pursuit() {
  formation::ControllerPlugin p;
  p.name = "pursuit";
  p.help = "followers pursue their slots behind the leader (proportional, damped)";
  p.needs_formation = true;  // it pursues slots, so the world must give a shape
  p.params = {
      formation::ParamSpec::number("pursuit_gain", 0.8, 0, 100, "1/s^2", "gain on the distance to the slot", true),
      formation::ParamSpec::number("slot_damping", 1.5, 0, 100, "1/s", "gain on the velocity relative to the leader"),
  };
  p.make = [](const formation::World& w) { return std::make_unique<Pursuit>(w); };
  formation::register_controller(p);
}

}  // namespace pursuit
