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

void Network::build_candidates(const std::vector<Vec2>& P) {
  const std::size_t n = w_.robots.size();
  const bool ranged = this->ranged();
  const double reach = w_.controller.strategy.comm_range + skin();
  if (ranged) {
    grid_.build(P, std::vector<double>(n, 0.0), 0.5 * reach);
    built_at_ = P;
  }
  fresh_.resize(n);
  for_each_slot(n, [&](std::size_t i) {
    // This receiver's possible senders in increasing j ...
    thread_local std::vector<std::uint32_t> near;
    near.clear();
    if (!adjacent_.empty()) {
      for (std::size_t j : adjacent_[i]) near.push_back(static_cast<std::uint32_t>(j));
    } else if (ranged) {
      const PointGrid& g = grid_;
      const std::size_t si = g.slot_of(i);
      const double xi = g.x(si), yi = g.y(si), r2 = reach * reach;
      g.for_each_slot_near(si, [&](std::size_t k) {
        const double dx = g.x(k) - xi, dy = g.y(k) - yi;
        if (dx * dx + dy * dy <= r2) near.push_back(static_cast<std::uint32_t>(g.id(k)));
      }, static_cast<int>(std::ceil(reach / g.cell())));
      std::sort(near.begin(), near.end());
    } else {
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) near.push_back(static_cast<std::uint32_t>(j));
    }
    // ... merged with what it still remembers of senders no longer among them.
    std::vector<Heard>& list = fresh_[i];
    list.clear();
    const Heard* old = entry_.data() + (start_.empty() ? 0 : start_[i]);
    const std::size_t olds = start_.empty() ? 0 : count_[i];
    std::size_t k = 0;
    for (std::uint32_t j : near) {
      for (; k < olds && old[k].from < j; ++k)
        if (old[k].linked != kNever) list.push_back(old[k]);
      if (k < olds && old[k].from == j) list.push_back(old[k++]);
      else list.push_back(Heard{j});
    }
    for (; k < olds; ++k)
      if (old[k].linked != kNever) list.push_back(old[k]);
  });
  // Receivers laid out in grid order (a range graph), so neighbours' entries lie near in
  // memory for this exchange and for the strategies' passes in their own grid order.
  order_.resize(n);
  rank_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    order_[k] = static_cast<std::uint32_t>(ranged ? grid_.id(k) : k);
    rank_[order_[k]] = static_cast<std::uint32_t>(k);
  }
  start_.assign(n, 0);
  count_.assign(n, 0);
  std::size_t total = 0;
  for (std::uint32_t i : order_) {
    start_[i] = total;
    count_[i] = static_cast<std::uint32_t>(fresh_[i].size());
    total += fresh_[i].size();
  }
  entry_.resize(total);
  for_each_slot(n, [&](std::size_t i) {
    Heard* out = entry_.data() + start_[i];
    for (const Heard& h : fresh_[i]) {
      *out = h;
      out->rank = rank_[h.from];
      ++out;
    }
  });
}

bool Network::moved_too_far(const std::vector<Vec2>& P) const {
  if (!ranged()) return false;
  const double half = 0.5 * skin(), lim = half * half;
  for (std::size_t i = 0; i < P.size(); ++i)
    if ((P[i] - built_at_[i]).squaredNorm() > lim) return true;
  return false;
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
    held_.assign(static_cast<std::size_t>(d + 2), std::vector<LeaderInfo>(relay_ ? n : 0));
    // The world stood still before step 0: everyone knew where the leader started.
    const std::size_t L = team.leader;
    before_start_.assign(relay_ ? n : 0, LeaderInfo{L, s.position[L], s.velocity[L], theta, -1});
  }
  step_ = t;
  past_p_[slot(t)] = s.position;
  past_v_[slot(t)] = s.velocity;
  past_theta_[slot(t)] = theta;
  const std::vector<Vec2>& P = past_p_[slot(tau)];
  const std::vector<Vec2>& V = past_v_[slot(tau)];
  const double theta_then = past_theta_[slot(tau)];
  if (start_.empty() || moved_too_far(P)) build_candidates(P);
  // A message sent at tau carries the sender's state then and what it knew of the leader
  // before that step's messages (one hop per step).
  const std::vector<LeaderInfo>& known_then = held_at(tau - 1);
  const std::vector<LeaderInfo>& before = held_at(t - 1);
  sent_p_.resize(n);
  sent_v_.resize(n);
  sent_in_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t j = order_[k];
    sent_p_[k] = P[j];
    sent_v_[k] = V[j];
    sent_in_[k] = team.member[j] && s.is_present(j);
  }
  const bool ranged = this->ranged();
  const double range = w_.controller.strategy.comm_range, r2 = range * range;
  const double forget = w_.communication.forget;
  if (relay_) next_.resize(n);
  // Every receiver reads the previous steps only and writes its own entries, so any
  // thread count gives the same bits.
  for_each_slot(n, [&](std::size_t slot) {
    const std::size_t i = order_[slot];
    Heard* box = entry_.data() + start_[i];
    const std::size_t count = count_[i];
    LeaderInfo best = relay_ ? before[i] : LeaderInfo{};
    if (!sent_in_[slot]) {
      // A receiver that is gone keeps nothing.
      for (std::size_t k = 0; k < count; ++k) box[k] = Heard{box[k].from, box[k].rank};
      if (relay_) next_[i] = best;
      return;
    }
    // The key of (seed, sending step, receiver): each link's draw is one mix of it and the sender.
    const std::uint64_t key = splitmix(splitmix(stream_key_ ^ static_cast<std::uint64_t>(tau)) ^ i);
    const Vec2 pi = sent_p_[slot];
    for (std::size_t k = 0; k < count; ++k) {
      Heard& h = box[k];
      const std::size_t j = h.from;
      const std::uint32_t r = h.rank;
      const bool linked = sent_in_[r] && (!ranged || (sent_p_[r] - pi).squaredNorm() <= r2) && !down(i, j);
      if (!linked) {
        // An entry whose link is gone stays until `forget` has passed since it was last linked.
        if (h.linked != kNever && static_cast<double>(tau - h.linked) * w_.time.dt > forget) h = Heard{h.from, h.rank};
        continue;
      }
      h.linked = tau;
      if (delivered(key, j, h)) {
        h.sent = tau;
        h.p = sent_p_[r];
        h.v = sent_v_[r];
        if (relay_) {
          const LeaderInfo got = team.leads(j) ? LeaderInfo{j, h.p, h.v, theta_then, tau} : known_then[j];
          if (got.stamp > best.stamp) best = got;
        }
      }
    }
    if (relay_) {
      if (team.leads(i)) best = LeaderInfo{i, s.position[i], s.velocity[i], theta, t};
      next_[i] = best;
    }
  });
  if (relay_) held_[held_slot(t)].swap(next_);
}

Edges Network::links(const std::vector<Vec2>& position, const State& s, const Team& team) const {
  const std::size_t n = w_.robots.size();
  std::vector<char> in(n, 0);
  for (std::size_t i = 0; i < n; ++i) in[i] = team.member[i] && s.is_present(i);
  const double range = w_.controller.strategy.comm_range;
  Edges out;
  if (ranged()) {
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
