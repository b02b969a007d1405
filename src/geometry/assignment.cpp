#include "assignment.hpp"

#include <limits>

namespace formation::detail {

std::vector<std::size_t> min_cost_assignment(const std::vector<double>& cost, std::size_t n) {
  // Rows are agents 1..n, columns targets 1..n; row 0 and column 0 are the method's sentinel.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0);
  std::vector<std::size_t> row_of(n + 1, 0), way(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    row_of[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<char> used(n + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = row_of[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = cost[(i0 - 1) * n + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<std::size_t> target(n, 0);
  for (std::size_t j = 1; j <= n; ++j)
    if (row_of[j] != 0) target[row_of[j] - 1] = j - 1;
  return target;
}

std::vector<std::size_t> greedy_assignment(const std::vector<double>& cost, std::size_t n) {
  std::vector<std::size_t> target(n, 0);
  std::vector<char> taken(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    std::size_t best = n;
    for (std::size_t t = 0; t < n; ++t)
      if (!taken[t] && (best == n || cost[a * n + t] < cost[a * n + best])) best = t;
    taken[best] = 1;
    target[a] = best;
  }
  return target;
}

}  // namespace formation::detail
