#include "network.hpp"

#include "../geometry/neighbor_grid.hpp"
#include "../random.hpp"
#include "avoidance.hpp"

#include <algorithm>
#include <cmath>

namespace formation::detail {

Network::Network(const World& w, bool relay_leader)
    : w_(w), relay_(relay_leader), stream_key_(splitmix(w.seed ^ (static_cast<std::uint64_t>(Stream::Communication) << 56))) {
  const auto& edges = w.controller.strategy.edges;
  if (edges) {
    adjacent_.resize(w.robots.size());
    for (const auto& [a, b] : *edges) {
      adjacent_[a].push_back(b);
      adjacent_[b].push_back(a);
    }
    for (auto& list : adjacent_) std::sort(list.begin(), list.end());
  }
}

void Network::set_link(std::size_t a, std::size_t b, bool up) {
  const std::pair<std::size_t, std::size_t> key(std::min(a, b), std::max(a, b));
  if (up) down_.erase(key);
  else down_.insert(key);
}

template <class F>
void Network::for_each_link(std::size_t i, const std::vector<Vec2>& position, const std::vector<char>& in,
                            F&& f) const {
  const double range = w_.controller.strategy.comm_range;
  if (!adjacent_.empty()) {
    for (std::size_t j : adjacent_[i])
      if (in[j] && !down(i, j)) f(j);
  } else if (std::isfinite(range)) {
    // Centre distance within range, on a grid of cells no smaller than the range.
    thread_local std::vector<std::size_t> near;
    near.clear();
    const PointGrid& g = grid_;
    const double xi = position[i].x(), yi = position[i].y(), r2 = range * range;
    const int rings = static_cast<int>(std::ceil(range / g.cell()));
    g.for_each_slot_near(g.slot_of(i), [&](std::size_t k) {
      const double dx = g.x(k) - xi, dy = g.y(k) - yi;
      if (dx * dx + dy * dy <= r2 && !down(i, g.id(k))) near.push_back(g.id(k));
    }, rings);
    std::sort(near.begin(), near.end());
    for (std::size_t j : near) f(j);
  } else {
    for (std::size_t j = 0; j < position.size(); ++j)
      if (j != i && in[j] && !down(i, j)) f(j);
  }
}

bool Network::delivered(std::uint64_t key, std::size_t j, Heard& h) const {
  const CommunicationSpec& c = w_.communication;
  // Two 32-bit uniforms from one mix of the receiver's key and the sender.
  const std::uint64_t z = splitmix(key ^ (static_cast<std::uint64_t>(j) * 0x9E3779B97F4A7C15ull));
  const double u1 = static_cast<double>(z >> 32) * 0x1.0p-32, u2 = static_cast<double>(z & 0xFFFFFFFFull) * 0x1.0p-32;
  switch (c.loss_model) {
    case LossModel::None: return true;
    case LossModel::Bernoulli: return u1 >= c.loss;
    case LossModel::Burst:
      if (h.bad) h.bad = !(u1 < c.p_bad_good);
      else h.bad = u1 < c.p_good_bad;
      return !(h.bad && u2 < c.loss_bad);
  }
  return true;
}

void Network::exchange(const State& s, const Team& team, double theta) {
  const std::size_t n = w_.robots.size();
  const std::int64_t d = w_.communication.delay, t = s.step, tau = t - d;
  if (step_ < 0) {
    past_p_.assign(static_cast<std::size_t>(d + 1), s.position);
    past_v_.assign(static_cast<std::size_t>(d + 1), s.velocity);
    past_theta_.assign(static_cast<std::size_t>(d + 1), theta);
    held_.assign(static_cast<std::size_t>(d + 2), std::vector<LeaderInfo>(n));
    inbox_.assign(n, {});
    spare_.assign(n, {});
    // The world stood still before step 0: everyone knew where the leader started.
    const std::size_t L = team.leader;
    before_start_.assign(n, relay_ ? LeaderInfo{L, s.position[L], s.velocity[L], theta, -1} : LeaderInfo{});
  }
  step_ = t;
  past_p_[slot(t)] = s.position;
  past_v_[slot(t)] = s.velocity;
  past_theta_[slot(t)] = theta;
  const std::vector<Vec2>& P = past_p_[slot(tau)];
  const std::vector<Vec2>& V = past_v_[slot(tau)];
  const double theta_then = past_theta_[slot(tau)];
  // A message sent at tau carries the sender's state then and what it knew of the leader
  // before that step's messages (one hop per step).
  const std::vector<LeaderInfo>& known_then = held_at(tau - 1);
  const std::vector<LeaderInfo>& before = held_at(t - 1);
  std::vector<LeaderInfo>& now = held_[held_slot(t)];
  in_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) in_[i] = team.member[i] && s.is_present(i);
  if (adjacent_.empty() && std::isfinite(w_.controller.strategy.comm_range)) {
    // Cells of half the range, looked at two rings out: less area searched than one ring of full cells.
    grid_.build(P, std::vector<double>(n, 0.0), 0.5 * w_.controller.strategy.comm_range, in_);
  }
  // Every receiver reads the previous steps only, so any thread count gives the same bits.
  next_.resize(n);
  const double forget = w_.communication.forget;
  for_each_slot(n, [&](std::size_t i) {
    LeaderInfo best = before[i];
    if (!in_[i]) {
      inbox_[i].clear();
      next_[i] = best;
      return;
    }
    // Last step's entries move to the spare buffer, which keeps its capacity.
    std::vector<Heard>& old = spare_[i];
    old.swap(inbox_[i]);
    std::vector<Heard>& box = inbox_[i];
    box.clear();
    // Old entries in order of sender, merged with the links of this step; an entry whose
    // link is gone stays until `forget` has passed since it was last linked.
    std::size_t k = 0;
    auto keep_older = [&](std::size_t upto) {
      for (; k < old.size() && old[k].from < upto; ++k)
        if (static_cast<double>(tau - old[k].linked) * w_.time.dt <= forget) box.push_back(old[k]);
    };
    // The key of (seed, sending step, receiver): each link's draw is one mix of it and the sender.
    const std::uint64_t key = splitmix(splitmix(stream_key_ ^ static_cast<std::uint64_t>(tau)) ^ i);
    for_each_link(i, P, in_, [&](std::size_t j) {
      keep_older(j);
      Heard h{static_cast<std::uint32_t>(j)};
      if (k < old.size() && old[k].from == j) h = old[k++];
      h.linked = tau;
      if (delivered(key, j, h)) {
        h.sent = tau;
        h.p = P[j];
        h.v = V[j];
        if (relay_) {
          const LeaderInfo got = team.leads(j) ? LeaderInfo{j, P[j], V[j], theta_then, tau} : known_then[j];
          if (got.stamp > best.stamp) best = got;
        }
      }
      box.push_back(h);
    });
    keep_older(SIZE_MAX);
    if (relay_ && team.leads(i)) best = LeaderInfo{i, s.position[i], s.velocity[i], theta, t};
    next_[i] = best;
  });
  now.swap(next_);
}

Edges Network::links(const std::vector<Vec2>& position, const State& s, const Team& team) const {
  const std::size_t n = w_.robots.size();
  std::vector<char> in(n, 0);
  for (std::size_t i = 0; i < n; ++i) in[i] = team.member[i] && s.is_present(i);
  const double range = w_.controller.strategy.comm_range;
  Edges out;
  if (adjacent_.empty() && std::isfinite(range)) {
    PointGrid g;
    g.build(position, std::vector<double>(n, 0.0), range, in);
    for (std::size_t k = 0; k < g.size(); ++k) {
      const std::size_t i = g.id(k);
      g.for_each_slot_near(k, [&](std::size_t m) {
        const std::size_t j = g.id(m);
        if (i < j && (position[j] - position[i]).squaredNorm() <= range * range && !down(i, j)) out.emplace_back(i, j);
      });
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!in[i]) continue;
    if (!adjacent_.empty()) {
      for (std::size_t j : adjacent_[i])
        if (i < j && in[j] && !down(i, j)) out.emplace_back(i, j);
    } else {
      for (std::size_t j = i + 1; j < n; ++j)
        if (in[j] && !down(i, j)) out.emplace_back(i, j);
    }
  }
  return out;
}

NetworkStats Network::stats(const State& s, const Team& team) const {
  const std::size_t n = w_.robots.size();
  std::vector<std::size_t> index(n, SIZE_MAX);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (team.member[i] && s.is_present(i)) index[i] = m++;
  const bool complete = w_.controller.strategy.edges == std::nullopt && !std::isfinite(w_.controller.strategy.comm_range);
  if (complete && down_.empty()) {
    // Every pair linked: lambda2 = n in closed form.
    NetworkStats st;
    st.nodes = static_cast<std::int64_t>(m);
    st.edges = static_cast<std::int64_t>(m * (m - (m > 0 ? 1 : 0)) / 2);
    st.components = m > 0 ? 1 : 0;
    st.lambda2 = m >= 2 ? static_cast<double>(m) : 0.0;
    return st;
  }
  Edges e = links(s.position, s, team);
  for (auto& [a, b] : e) {
    a = index[a];
    b = index[b];
  }
  return network_stats(m, e);
}

}  // namespace formation::detail
