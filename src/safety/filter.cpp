#include "filter.hpp"

#include "../parallel.hpp"

#include <algorithm>
#include <cmath>

namespace formation {

struct SafetyFilter::Impl {
  const World& world;
  std::unique_ptr<detail::safety::Filter> filter;
  std::vector<detail::safety::RobotResult> results;
  explicit Impl(const World& w) : world(w) {
    switch (w.safety.type) {
      case SafetyType::None: break;
      case SafetyType::Cbf: filter = detail::safety::make_cbf(w); break;
      case SafetyType::Orca: filter = detail::safety::make_orca(w); break;
    }
  }
};

SafetyFilter::SafetyFilter(const World& world) : impl_(std::make_unique<Impl>(world)) {}
SafetyFilter::~SafetyFilter() = default;

bool SafetyFilter::active() const { return impl_->filter != nullptr; }

SafetyStep SafetyFilter::filter(const State& state, std::vector<Vec2>& u) {
  SafetyStep out;
  Impl& m = *impl_;
  if (!m.filter) return out;
  m.filter->prepare(state);
  const std::size_t n = u.size();
  m.results.assign(n, {});
  // Each robot reads the snapshot and its own u_hat alone: any split over threads gives
  // the same bits.
  auto one = [&](std::size_t i) {
    if (state.is_present(i)) m.results[i] = m.filter->robot(state, i, u[i]);
    else m.results[i].u = u[i];
  };
  if (n >= 2048) {
    detail::parallel_for(n, 128, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) one(i);
    });
  } else {
    for (std::size_t i = 0; i < n; ++i) one(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const detail::safety::RobotResult& r = m.results[i];
    if (r.u != u[i]) {
      ++out.interventions;
      out.max_correction = std::max(out.max_correction, (r.u - u[i]).norm());
    }
    out.infeasible += r.feasible ? 0 : 1;
    out.over_max_accel += r.over_max_accel ? 1 : 0;
    out.min_barrier = std::min(out.min_barrier, r.min_barrier);
    u[i] = r.u;
  }
  return out;
}

}  // namespace formation
