#include "lp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation::detail::safety {

Line half_plane(const Vec2& a, double b) {
  const double n = a.norm();
  const Vec2 u = a / n;
  // On the left of direction (-u.y, u.x) lie the points with u . x <= b / n.
  return Line{Vec2(u * (b / n)), Vec2(-u.y(), u.x())};
}

bool program1(const std::vector<Line>& lines, std::size_t k, double radius, const Vec2& target, bool direction_opt,
              Vec2& result) {
  const Line& l = lines[k];
  // Where line k crosses the disc: point + t direction, t in [lo, hi].
  const double along = l.point.dot(l.direction);
  const double disc = along * along + radius * radius - l.point.squaredNorm();
  if (disc < 0) return false;  // the disc lies wholly outside line k
  const double root = std::sqrt(disc);
  double lo = -along - root, hi = -along + root;
  for (std::size_t i = 0; i < k; ++i) {
    const Line& m = lines[i];
    const double den = det(l.direction, m.direction);
    const double num = det(m.direction, l.point - m.point);
    if (std::abs(den) <= kParallel) {
      // Parallel: line i keeps all of line k, or none of it.
      if (num < 0) return false;
      continue;
    }
    const double t = num / den;
    if (den >= 0) hi = std::min(hi, t);  // line i bounds k on the right
    else lo = std::max(lo, t);           // on the left
    if (lo > hi) return false;
  }
  if (direction_opt) {
    result = l.point + (target.dot(l.direction) > 0 ? hi : lo) * l.direction;
  } else {
    const double t = std::clamp(l.direction.dot(target - l.point), lo, hi);
    result = l.point + t * l.direction;
  }
  return true;
}

std::size_t program2(const std::vector<Line>& lines, double radius, const Vec2& target, bool direction_opt,
                     Vec2& result) {
  if (direction_opt) result = target * radius;  // target is a unit vector here
  else if (target.squaredNorm() > radius * radius) result = target.normalized() * radius;
  else result = target;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (violation(lines[i], result) <= 0) continue;
    // The optimum moves onto line i.
    const Vec2 before = result;
    if (!program1(lines, i, radius, target, direction_opt, result)) {
      result = before;
      return i;
    }
  }
  return lines.size();
}

void program3(const std::vector<Line>& lines, std::size_t hard, std::size_t begin, double radius, Vec2& result) {
  double worst = 0;
  for (std::size_t i = begin; i < lines.size(); ++i) {
    if (violation(lines[i], result) <= worst) continue;
    // Minimise the largest violation among lines [hard, i] as a 2-D program over the
    // bisectors of line i with each earlier soft line, the hard lines kept as they are.
    thread_local std::vector<Line> projected;  // scratch, without allocating each time
    projected.assign(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(hard));
    for (std::size_t j = hard; j < i; ++j) {
      Line p;
      const double d = det(lines[i].direction, lines[j].direction);
      if (std::abs(d) <= kParallel) {
        if (lines[i].direction.dot(lines[j].direction) > 0) continue;  // same way: j adds nothing
        p.point = 0.5 * (lines[i].point + lines[j].point);
      } else {
        p.point = lines[i].point + (det(lines[j].direction, lines[i].point - lines[j].point) / d) * lines[i].direction;
      }
      p.direction = (lines[j].direction - lines[i].direction).normalized();
      projected.push_back(p);
    }
    const Vec2 before = result;
    // Farthest into line i's allowed side: along its inward normal.
    if (program2(projected, radius, Vec2(-lines[i].direction.y(), lines[i].direction.x()), true, result) <
        projected.size())
      result = before;  // only rounding can get here (the point was feasible): keep it
    worst = violation(lines[i], result);
  }
}

bool solve(const std::vector<Line>& lines, std::size_t hard, double radius, const Vec2& target, Vec2& result) {
  const std::size_t failed = program2(lines, radius, target, false, result);
  if (failed == lines.size()) return true;
  program3(lines, hard, failed, radius, result);
  return false;
}

}  // namespace formation::detail::safety
