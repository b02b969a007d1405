#include "path.hpp"

#include <algorithm>
#include <limits>

namespace formation::detail {

void PathFollower::reset(const Vec2& start, const std::vector<Vec2>& waypoints, const Vec2& goal) {
  v_.clear();
  v_.push_back(start);
  v_.insert(v_.end(), waypoints.begin(), waypoints.end());
  v_.push_back(goal);
  arc_.assign(1, 0.0);
  for (std::size_t k = 1; k < v_.size(); ++k) arc_.push_back(arc_.back() + (v_[k] - v_[k - 1]).norm());
  s_ = 0;
}

Vec2 PathFollower::at(double t) const {
  if (t <= 0) return v_.front();
  for (std::size_t k = 1; k < v_.size(); ++k)
    if (t <= arc_[k]) {
      const double len = arc_[k] - arc_[k - 1];
      return len > 0 ? v_[k - 1] + (t - arc_[k - 1]) / len * (v_[k] - v_[k - 1]) : v_[k];
    }
  return v_.back();
}

void PathFollower::advance(const Vec2& p, double reach) {
  const double lo = s_, hi = std::min(total(), s_ + reach);
  double best = std::numeric_limits<double>::infinity(), best_s = s_;
  for (std::size_t k = 1; k < v_.size(); ++k) {
    const double a = arc_[k - 1], b = arc_[k];
    if (b < lo || a > hi) continue;
    const double len = b - a;
    // The leg's part inside the window, [t0, t1] in arc length.
    const double t0 = std::max(a, lo), t1 = std::min(b, hi);
    double t = t0;
    Vec2 q = v_[k - 1];
    if (len > 0) {
      const Vec2 e = (v_[k] - v_[k - 1]) / len;
      t = std::clamp(a + (p - v_[k - 1]).dot(e), t0, t1);
      q = v_[k - 1] + (t - a) * e;
    }
    const double d = (q - p).squaredNorm();
    if (d < best) {
      best = d;
      best_s = t;
    }
  }
  s_ = std::max(s_, best_s);
}

std::vector<Vec2> PathFollower::ahead() const {
  std::vector<Vec2> out;
  for (std::size_t k = 1; k + 1 < v_.size(); ++k)
    if (arc_[k] > s_) out.push_back(v_[k]);
  return out;
}

}  // namespace formation::detail
