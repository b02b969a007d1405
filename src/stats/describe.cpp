#include "describe.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation::detail::stats {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The median of a resample given as counts per sorted value: the middle order statistic,
// or the mean of the two middle ones.
double median_of_counts(const std::vector<double>& sorted, const std::vector<std::uint32_t>& count) {
  const std::size_t n = sorted.size(), lo = (n - 1) / 2, hi = n / 2;
  double a = kNaN;
  std::size_t seen = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (count[k] == 0) continue;
    const std::size_t next = seen + count[k];
    if (std::isnan(a) && lo < next) a = sorted[k];
    if (hi < next) return (a + sorted[k]) / 2;
    seen = next;
  }
  return a;
}

// quantile() of `v` as if sorted, by selecting its two order statistics instead of
// sorting all of them (the bootstrap's 10,000 medians); `v` is reordered.
double selected_quantile(std::vector<double>& v, double q) {
  const double h = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double a = v[lo];
  const double b = lo + 1 < v.size() ? *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo + 1), v.end()) : a;
  return a + (h - static_cast<double>(lo)) * (b - a);
}

}  // namespace

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

double t975(std::int64_t dof) {
  const boost::math::students_t_distribution<double> t(static_cast<double>(dof));
  return boost::math::quantile(boost::math::complement(t, 0.025));
}

Description describe(std::vector<double> v, std::uint64_t group, bool bootstrap) {
  Description d{v.size(), kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  double sum = 0;
  for (double x : v) sum += x;
  d.mean = sum / static_cast<double>(n);
  d.median = quantile(v, 0.5);
  d.range_low = quantile(v, 0.025);
  d.range_high = quantile(v, 0.975);
  if (n >= 2) {
    double ss = 0;  // two passes: the squares about the mean
    for (double x : v) ss += (x - d.mean) * (x - d.mean);
    d.sd = std::sqrt(ss / static_cast<double>(n - 1));
    const double half = t975(static_cast<std::int64_t>(n - 1)) * d.sd / std::sqrt(static_cast<double>(n));
    d.mean_low = d.mean - half;
    d.mean_high = d.mean + half;
  }
  if (!bootstrap) return d;
  // The percentile bootstrap of the median.
  std::vector<double> medians = bootstrap_medians(v, group);
  d.median_low = selected_quantile(medians, 0.025);
  d.median_high = selected_quantile(medians, 0.975);
  return d;
}

std::vector<double> bootstrap_medians(const std::vector<double>& sorted, std::uint64_t group, int resamples) {
  // Each resample as counts per sorted value: its median found in one pass, no sort.
  const std::size_t n = sorted.size();
  std::vector<double> medians(static_cast<std::size_t>(std::max(resamples, 0)));
  if (n == 0) return medians;
  std::uint64_t state = kBootstrapSeed + group;
  std::vector<std::uint32_t> count(n);
  for (double& m : medians) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t k = 0; k < n; ++k) {
      const double u = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
      ++count[std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)))];
    }
    m = median_of_counts(sorted, count);
  }
  return medians;
}

std::pair<double, double> wilson(std::int64_t k, std::int64_t n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double d = 1 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / d;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / d;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double mcnemar_exact(std::int64_t b, std::int64_t c) {
  const std::int64_t n = b + c, m = std::min(b, c);
  if (n == 0) return 1.0;
  // sum_{k <= m} C(n, k) 2^-n, with each term from the last in logs (no overflow at large n).
  double sum = 0;
  for (std::int64_t k = 0; k <= m; ++k)
    sum += std::exp(std::lgamma(static_cast<double>(n + 1)) - std::lgamma(static_cast<double>(k + 1)) -
                    std::lgamma(static_cast<double>(n - k + 1)) - static_cast<double>(n) * std::log(2.0));
  return std::min(1.0, 2 * sum);
}

}  // namespace formation::detail::stats
