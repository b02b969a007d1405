#pragma once
// Communication (docs/sensing.md): states travel as messages along
// the graph (a range, fixed edges, or every pair), `delay` steps late, each lost
// (Bernoulli or Gilbert-Elliott) by a draw keyed on (seed, step, receiver, sender).
// Every receiver keeps the last message from each robot it is linked to, and the
// freshest leader state it has heard of (relayed hop by hop).

#include <formation/graph.hpp>
#include <formation/shape.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include "../geometry/neighbor_grid.hpp"

#include <cstdint>
#include <limits>
#include <set>
#include <vector>

namespace formation::detail {

inline constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();

// What a robot knows of the leader: its index, state and heading when it was sent.
struct LeaderInfo {
  std::size_t leader = 0;
  Vec2 p = Vec2::Zero(), v = Vec2::Zero();
  double theta = 0;
  std::int64_t stamp = kNever;  // the step it describes; kNever: nothing heard
  bool known() const { return stamp != kNever; }
};

// The last message from one linked robot.
struct Heard {
  std::uint32_t from = 0;
  std::uint32_t rank = 0;      // where `from` lies in the receivers' order (Network's layout)
  std::int64_t sent = kNever;  // the step whose state it carries; kNever: none arrived yet
  Vec2 p = Vec2::Zero(), v = Vec2::Zero();
  std::int64_t linked = kNever;  // the last sending step at which the link was in the graph
  bool bad = false;  // Gilbert-Elliott state of the link
};

// A receiver's inbox: a range of one buffer.
class HeardList {
 public:
  HeardList(const Heard* b, std::size_t n) : b_(b), n_(n) {}
  const Heard* begin() const { return b_; }
  const Heard* end() const { return b_ + n_; }
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  const Heard& operator[](std::size_t k) const { return b_[k]; }

 private:
  const Heard* b_;
  std::size_t n_;
};

class Network {
 public:
  // `relay_leader`: keep and pass on leader states (leader_follower, behavior).
  Network(const World& w, bool relay_leader);

  bool modelled() const { return w_.communication.modelled; }
  void set_link(std::size_t a, std::size_t b, bool up);

  // Messages of step s.step: sent at s.step - delay (the state then; before step 0 the
  // initial state), received now. Call once per step, in order. `theta`: the heading
  // the leader broadcasts.
  void exchange(const State& s, const Team& team, double theta);

  // An entry for each robot that may be linked to i, by sender: the last message from it
  // if it was linked when this step's messages were sent, or within the last
  // `communication.forget` seconds; otherwise `sent` is kNever (nothing to use).
  HeardList heard(std::size_t i) const { return {entry_.data() + start_[i], count_[i]}; }
  // Asks the cache for i's entries ahead of heard(i): a strategy's pass visits receivers
  // in its own grid order, so their entries are not where the last receiver's ended.
  void prefetch(std::size_t i) const {
    const char* b = reinterpret_cast<const char*>(entry_.data() + start_[i]);
    const char* e = reinterpret_cast<const char*>(entry_.data() + start_[i] + count_[i]);
    for (; b < e; b += 64) __builtin_prefetch(b);
  }
  const LeaderInfo& leader_info(std::size_t i) const { return held_at(step_)[i]; }
  // The step whose states this step's messages carry (step - delay).
  std::int64_t sent_now() const { return step_ - w_.communication.delay; }
  // Where the sender of h is now, as a receiver guesses it: moved on at its last velocity
  // for as many steps as the message is older than the link's delay (lost or cut off).
  Vec2 extrapolated(const Heard& h) const {
    return h.p + static_cast<double>(sent_now() - h.sent) * w_.time.dt * h.v;
  }

  // The graph in state s among the team's present members (network.csv).
  NetworkStats stats(const State& s, const Team& team) const;
  // Its edges, (a, b) with a < b.
  Edges links(const std::vector<Vec2>& position, const State& s, const Team& team) const;

 private:
  // Ring slots: states for steps t - delay .. t, what robots knew for t - delay - 1 .. t.
  std::size_t slot(std::int64_t step) const {
    return static_cast<std::size_t>(std::max<std::int64_t>(step, 0) % (w_.communication.delay + 1));
  }
  std::size_t held_slot(std::int64_t step) const {
    return static_cast<std::size_t>(step % (w_.communication.delay + 2));
  }
  const std::vector<LeaderInfo>& held_at(std::int64_t step) const {
    return step < 0 ? before_start_ : held_[held_slot(step)];
  }
  bool down(std::size_t a, std::size_t b) const {
    return !down_.empty() && down_.count({std::min(a, b), std::max(a, b)}) > 0;
  }
  // Who may be linked to whom: fixed edges, every pair, or for a range graph every pair
  // within range + skin() at the positions P (a Verlet list). Entries still remembered
  // carry over; the rest start empty. A range graph's lists are rebuilt once some robot
  // has moved skin()/2 since, so every pair within range is always among them.
  void build_candidates(const std::vector<Vec2>& P);
  bool moved_too_far(const std::vector<Vec2>& P) const;
  double skin() const { return 0.25 * w_.controller.strategy.comm_range; }
  // Links by centre distance (comm_range), rather than fixed edges or every pair.
  bool ranged() const { return adjacent_.empty() && std::isfinite(w_.controller.strategy.comm_range); }
  bool delivered(std::uint64_t key, std::size_t j, Heard& h) const;

  const World& w_;
  bool relay_;
  std::uint64_t stream_key_;
  std::vector<std::vector<std::size_t>> adjacent_;  // fixed edges, both directions
  std::set<std::pair<std::size_t, std::size_t>> down_;
  std::vector<std::vector<Vec2>> past_p_, past_v_;   // ring of delay + 1 states
  std::vector<double> past_theta_;                    // and the leader's heading then
  std::vector<std::vector<LeaderInfo>> held_;         // ring: what each robot knew at that step
  std::vector<LeaderInfo> before_start_;              // known before step 0: the initial leader state
  std::vector<std::size_t> start_;                    // receiver i's entries: count_[i] from start_[i]
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> order_;                  // receivers in the order their entries lie
  std::vector<Heard> entry_;
  std::vector<std::vector<Heard>> fresh_;             // scratch for build_candidates
  std::vector<Vec2> built_at_;                        // positions the range lists were built on
  std::vector<LeaderInfo> next_;                      // what each knows after this step (relay only)
  std::vector<std::uint32_t> rank_;                   // rank_[order_[k]] = k
  // This step's sent states, and whether each robot is a present member, in order_'s
  // order: a receiver's senders lie near it there, so reading them stays in cache.
  std::vector<Vec2> sent_p_, sent_v_;
  std::vector<char> sent_in_;
  PointGrid grid_;                                    // for building range lists
  std::int64_t step_ = -1;
};

}  // namespace formation::detail
