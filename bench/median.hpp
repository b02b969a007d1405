#pragma once
// The median the benchmark programs report (docs/performance.md: medians of rounds).
#include <algorithm>
#include <vector>

namespace formation::bench {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace formation::bench
