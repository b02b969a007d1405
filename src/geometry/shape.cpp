#include <formation/shape.hpp>

#include <algorithm>
#include <cmath>

namespace formation {

std::vector<Vec2> generated_slots(const std::string& shape, std::size_t n, double sp) {
  constexpr double kPi = 3.14159265358979323846;
  std::vector<Vec2> d(n, Vec2::Zero());
  for (std::size_t k = 1; k < n; ++k) {
    const double m = static_cast<double>((k + 1) / 2);  // ceil(k/2)
    const double side = k % 2 == 1 ? 1.0 : -1.0;        // + (left) for odd k
    if (shape == "column") d[k] = Vec2(-static_cast<double>(k) * sp, 0);
    else if (shape == "line") d[k] = Vec2(0, side * m * sp);
    else if (shape == "wedge") d[k] = Vec2(-m * sp, side * m * sp);
    else {
      const double R = sp / (2 * std::sin(kPi / static_cast<double>(n)));
      const double a = 2 * kPi * static_cast<double>(k) / static_cast<double>(n);
      d[k] = Vec2(-R + R * std::cos(a), R * std::sin(a));
    }
  }
  return d;
}

Vec2 rotate(double theta, const Vec2& d) {
  const double c = std::cos(theta), s = std::sin(theta);
  return Vec2(c * d.x() - s * d.y(), s * d.x() + c * d.y());
}

double shape_error(const std::vector<Vec2>& p, const std::vector<Vec2>& d) {
  const std::size_t n = p.size();
  if (n < 2) return 0;
  Vec2 pbar = Vec2::Zero(), dbar = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    pbar += p[i];
    dbar += d[i];
  }
  pbar /= static_cast<double>(n);
  dbar /= static_cast<double>(n);
  double pp = 0, dd = 0, a = 0, b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 P = p[i] - pbar, D = d[i] - dbar;
    pp += P.squaredNorm();
    dd += D.squaredNorm();
    a += D.dot(P);
    b += D.x() * P.y() - D.y() * P.x();
  }
  const double e2 = (pp + dd - 2 * std::hypot(a, b)) / static_cast<double>(n);
  return std::sqrt(std::max(0.0, e2));
}

void HeadingFilter::reset(const Vec2& p_ref, const Vec2& goal) {
  const Vec2 g = goal - p_ref;
  const double n = g.norm();
  e_ = n > 0 ? Vec2(g / n) : Vec2(1, 0);
}

void HeadingFilter::update(const Vec2& v_ref, double h) {
  const double speed = v_ref.norm();
  if (!(speed > spec_->heading_min_speed)) return;
  const double lambda = std::min(1.0, h / spec_->heading_filter);
  const Vec2 sum = e_ + lambda * (v_ref / speed - e_);
  const double n = sum.norm();
  if (n > 0) e_ = sum / n;
}

double HeadingFilter::theta() const { return spec_->angle ? *spec_->angle : std::atan2(e_.y(), e_.x()); }

}  // namespace formation
