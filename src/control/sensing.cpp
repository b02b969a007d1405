#include "sensing.hpp"

#include <algorithm>

namespace formation::detail {

Sensing::Sensing(const World& w) : w_(w), seed_(w.seed), spec_(w.sensing) {
  spec_.resize(w.robots.size());
  for (const Robot& r : w.robots) radius_.push_back(r.radius);
  r_max_ = w.max_robot_radius();
  for (const SensingSpec& s : spec_) {
    active_ = active_ || !s.ideal();
    deepest_ = std::max(deepest_, s.delay);
  }
  for (const Event& e : w.events)
    if (e.kind == EventKind::Sensor) active_ = true;
  // Cells that one ring of which covers a repulsion reach with its margin.
  double margin_max = 0;
  for (const SensingSpec& s : spec_) margin_max = std::max(margin_max, margin(s));
  cell_ = std::max(w.controller.robot_range, w.controller.strategy.robot_sphere) + margin_max + 2 * r_max_;
  if (active_) build_obstacles();
  find_delays();
}

void Sensing::find_delays() {
  uniform_ = std::all_of(spec_.begin(), spec_.end(), [&](const SensingSpec& s) {
    const SensingSpec& a = spec_.front();
    return s.range == a.range && s.position_noise == a.position_noise && s.velocity_noise == a.velocity_noise &&
           s.delay == a.delay;
  });
  delays_.clear();
  for (const SensingSpec& sp : spec_) delays_.push_back(sp.delay);
  std::sort(delays_.begin(), delays_.end());
  delays_.erase(std::unique(delays_.begin(), delays_.end()), delays_.end());
}

void Sensing::set(std::size_t i, const SensingSpec& spec) {
  spec_[i] = spec;
  active_ = true;
  only_ = nullptr;  // until the next update() builds the grids for the delays now in use
  build_obstacles();
  find_delays();
}

void Sensing::build_obstacles() {
  double margin_max = 0;
  for (const SensingSpec& s : spec_) margin_max = std::max(margin_max, margin(s));
  const double reach = std::max(w_.controller.obstacle_range, w_.controller.strategy.obstacle_sphere);
  obstacles_.build(w_, reach + r_max_ + margin_max);
}

void Sensing::update(const State& s) {
  if (!active_) return;
  if (step_ < 0) {
    past_p_.assign(static_cast<std::size_t>(deepest_ + 1), s.position);
    past_v_.assign(static_cast<std::size_t>(deepest_ + 1), s.velocity);
    past_o_.assign(static_cast<std::size_t>(deepest_ + 1), s.obstacle_position);
    past_in_.assign(static_cast<std::size_t>(deepest_ + 1), s.obstacle_present);
  }
  step_ = s.step;
  present_ = s.present;
  past_p_[ring(step_)] = s.position;
  past_v_[ring(step_)] = s.velocity;
  if (!w_.dynamic_obstacles.empty()) {
    past_o_[ring(step_)] = s.obstacle_position;
    past_in_[ring(step_)] = s.obstacle_present;
  }
  for (std::int64_t d : delays_) grids_[d].points.build(past_p_[ring(step_ - d)], radius_, cell_, s.present);
  only_ = delays_.size() == 1 ? &grids_[delays_.front()] : nullptr;
}

}  // namespace formation::detail
