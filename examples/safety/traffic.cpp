// A shipped plug-in for the safety worlds (docs/safety.md): controller.type `traffic`.
//  - Robots whose name starts with `cross` are crossing traffic: each drives straight for
//    the point opposite its start about (center_x, center_y), as in RVO2's Circle example.
//  - The others are a pure leader-follower team: the leader heads for the goal, each
//    follower for its slot, with the leader's velocity fed forward.
// Nobody avoids anybody: without a safety filter the crossing robots run into the team
// and each other, which is what the filters are there to prevent.
//   formation run --plugin build/examples/safety/libtraffic.so examples/safety/circle.yaml
#include <formation/plugin.hpp>

#include <memory>
#include <string>
#include <vector>

namespace {

using formation::Vec2;

class Traffic final : public formation::CustomController {
 public:
  explicit Traffic(const formation::World& w)
      : center_(w.controller.params.number("center_x"), w.controller.params.number("center_y")),
        gain_(w.controller.params.number("cross_gain")),
        slot_gain_(w.controller.params.number("slot_gain")) {
    for (const formation::Robot& r : w.robots) {
      crossing_.push_back(r.name.rfind("cross", 0) == 0);
      target_.push_back(2 * center_ - r.position);
    }
  }

  void compute(const formation::ControlView& view, std::vector<Vec2>& u) override {
    const formation::World& w = view.world();
    const formation::State& s = view.state();
    const double damping = w.controller.damping;
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      const Vec2& p = s.position[i];
      const Vec2& v = s.velocity[i];
      if (crossing_[i]) {
        u[i] = gain_ * (target_[i] - p) - damping * v;
      } else if (!view.member(i)) {
        continue;
      } else if (view.leads(i)) {
        u[i] = w.controller.goal_gain * (view.goal() - p) - damping * v;
      } else if (w.formation) {
        u[i] = slot_gain_ * (view.reference().slots[i] - p) + 2.0 * (view.leader_velocity() - v);
      }
    }
  }

 private:
  Vec2 center_;
  double gain_, slot_gain_;
  std::vector<char> crossing_;
  std::vector<Vec2> target_;
};

}  // namespace

FORMATION_PLUGIN {
  formation::ControllerPlugin p;
  p.name = "traffic";
  p.help = "crossing robots (named cross*) drive for the point opposite their start; the rest follow a leader; "
           "nobody avoids anybody (for the safety filters)";
  p.params = {
      formation::ParamSpec::number("center_x", 0, -1e5, 1e5, "m", "x of the point each crossing robot drives through"),
      formation::ParamSpec::number("center_y", 0, -1e5, 1e5, "m", "y of that point"),
      formation::ParamSpec::number("cross_gain", 0.5, 0, 100, "1/s^2", "crossing robots: gain on the distance to the target"),
      formation::ParamSpec::number("slot_gain", 1.0, 0, 100, "1/s^2", "followers: gain on the distance to the slot"),
  };
  p.make = [](const formation::World& w) { return std::make_unique<Traffic>(w); };
  formation::register_controller(p);
}
