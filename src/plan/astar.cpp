#include "astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace formation::detail {
namespace {

constexpr double kPlanDiagonal = 1.4142135623730951;
// The eight moves: four sides, then four diagonals.
constexpr int kPlanDx[8] = {1, 0, -1, 0, 1, -1, -1, 1};
constexpr int kPlanDy[8] = {0, 1, 0, -1, 1, 1, -1, -1};

// An indexed binary heap of open cells keyed by (f, -g, cell): decrease-key in place, so
// it never holds a cell twice. The keys live in the entries, not in per-cell arrays: a
// 16-million-cell grid then needs only g and the heap's index per cell.
class PlanOpenList {
 public:
  explicit PlanOpenList(std::vector<std::int32_t>& at) : at_(at) {}
  bool empty() const { return heap_.empty(); }
  void push_or_lower(int c, double f, double g) {
    std::int32_t& k = at_[static_cast<std::size_t>(c)];
    if (k < 0) {
      k = static_cast<std::int32_t>(heap_.size());
      heap_.push_back({f, g, c});
    } else {
      heap_[static_cast<std::size_t>(k)] = {f, g, c};
    }
    up(static_cast<std::size_t>(k));
  }
  int pop() {
    const int top = heap_.front().cell;
    at_[static_cast<std::size_t>(top)] = -1;
    heap_.front() = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      at_[static_cast<std::size_t>(heap_.front().cell)] = 0;
      down(0);
    }
    return top;
  }

 private:
  struct Entry {
    double f, g;
    int cell;
  };
  static bool before(const Entry& a, const Entry& b) {
    if (a.f != b.f) return a.f < b.f;
    if (a.g != b.g) return a.g > b.g;
    return a.cell < b.cell;
  }
  void place(std::size_t k, const Entry& e) {
    heap_[k] = e;
    at_[static_cast<std::size_t>(e.cell)] = static_cast<std::int32_t>(k);
  }
  void up(std::size_t k) {
    const Entry e = heap_[k];
    while (k > 0) {
      const std::size_t parent = (k - 1) / 2;
      if (!before(e, heap_[parent])) break;
      place(k, heap_[parent]);
      k = parent;
    }
    place(k, e);
  }
  void down(std::size_t k) {
    const Entry e = heap_[k];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t child = 2 * k + 1;
      if (child >= n) break;
      if (child + 1 < n && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], e)) break;
      place(k, heap_[child]);
      k = child;
    }
    place(k, e);
  }
  std::vector<Entry> heap_;
  std::vector<std::int32_t>& at_;
};

}  // namespace

GridPath astar(const PlanGrid& g, int start, int goal) {
  GridPath out;
  if (start < 0 || goal < 0 || !g.free(start) || !g.free(goal)) return out;
  const std::size_t n = g.size();
  const int gx = goal % g.nx, gy = goal / g.nx;
  auto h = [&](int c) {
    const double dx = std::abs(c % g.nx - gx), dy = std::abs(c / g.nx - gy);
    return dx + dy + (kPlanDiagonal - 2) * std::min(dx, dy);
  };
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> at(n, -1);
  // Per cell: 0-7 the move that reached it, 8 not reached, +16 once closed.
  std::vector<std::uint8_t> from(n, 8);
  PlanOpenList open(at);
  cost[static_cast<std::size_t>(start)] = 0;
  open.push_or_lower(start, h(start), 0);
  bool found = false;
  while (!open.empty()) {
    const int c = open.pop();
    const std::size_t cu = static_cast<std::size_t>(c);
    from[cu] |= 16;
    ++out.expanded;
    if (c == goal) {
      found = true;
      break;
    }
    const int ci = c % g.nx, cj = c / g.nx;
    for (int m = 0; m < 8; ++m) {
      const int i = ci + kPlanDx[m], j = cj + kPlanDy[m];
      if (i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
      const int nb = g.index(i, j);
      if (!g.free(nb) || (from[static_cast<std::size_t>(nb)] & 16)) continue;
      if (m >= 4 && (!g.free(g.index(ci + kPlanDx[m], cj)) || !g.free(g.index(ci, cj + kPlanDy[m])))) continue;
      const double step = m < 4 ? 1.0 : kPlanDiagonal;
      const double through = cost[cu] + step;
      const std::size_t nu = static_cast<std::size_t>(nb);
      if (through < cost[nu]) {
        cost[nu] = through;
        from[nu] = static_cast<std::uint8_t>(m);
        open.push_or_lower(nb, through + h(nb), through);
      }
    }
  }
  if (!found) return out;
  for (int c = goal;;) {
    out.cells.push_back(c);
    if (c == start) break;
    const int m = from[static_cast<std::size_t>(c)] & 15;
    c = g.index(c % g.nx - kPlanDx[m], c / g.nx - kPlanDy[m]);
  }
  std::reverse(out.cells.begin(), out.cells.end());
  out.length = cost[static_cast<std::size_t>(goal)] * g.res;
  return out;
}

bool line_of_sight(const PlanGrid& g, int a, int b) {
  // Amanatides and Woo's traversal from centre to centre, in exact integers: the k-th
  // side crossed in x lies at t = (2k + 1) / (2 |di|), the k-th in y at (2k + 1) / (2 |dj|).
  int i = a % g.nx, j = a / g.nx;
  const int bi = b % g.nx, bj = b / g.nx;
  const long long ai = std::abs(bi - i), aj = std::abs(bj - j);
  const int si = bi > i ? 1 : -1, sj = bj > j ? 1 : -1;
  long long ki = 0, kj = 0;  // sides crossed so far
  if (!g.free(a)) return false;
  while (ki < ai || kj < aj) {
    // Compare (2 ki + 1) / ai with (2 kj + 1) / aj; a finished axis never comes next.
    const long long x = ki < ai ? (2 * ki + 1) * aj : -1, y = kj < aj ? (2 * kj + 1) * ai : -1;
    const bool step_i = kj >= aj || (ki < ai && x < y);
    const bool step_j = ki >= ai || (kj < aj && y < x);
    if (step_i) {
      i += si;
      ++ki;
    } else if (step_j) {
      j += sj;
      ++kj;
    } else {
      // Through a corner: both cells beside it must be free.
      if (!g.free(g.index(i + si, j)) || !g.free(g.index(i, j + sj))) return false;
      i += si;
      j += sj;
      ++ki;
      ++kj;
    }
    if (!g.free(g.index(i, j))) return false;
  }
  return true;
}

std::vector<int> string_pull(const PlanGrid& g, const std::vector<int>& cells) {
  std::vector<int> kept;
  if (cells.empty()) return kept;
  kept.push_back(cells.front());
  std::size_t k = 0;
  while (k + 1 < cells.size()) {
    std::size_t next = k + 1;
    while (next + 1 < cells.size() && line_of_sight(g, cells[k], cells[next + 1])) ++next;
    kept.push_back(cells[next]);
    k = next;
  }
  return kept;
}

}  // namespace formation::detail
