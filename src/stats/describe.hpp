#pragma once
// The statistics a sweep prints per group of runs (docs/sweeps.md "The columns"): the
// mean with its Student t interval, the standard deviation, the median with a percentile
// bootstrap interval, the 2.5-97.5 % range of the runs, Wilson intervals of rates, and
// McNemar's exact test of paired rates. Pure functions of their numbers, so a sweep's
// tables are the same bytes at any job count, resumed, sharded or merged.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace formation::detail::stats {

/// The bootstrap's documented seed: group g of a table draws from splitmix64 seeded with
/// kBootstrapSeed + g.
inline constexpr std::uint64_t kBootstrapSeed = 20261222;
/// Resamples of the median's bootstrap.
inline constexpr int kBootstrapResamples = 10000;

/// Linear interpolation between order statistics of sorted values (numpy's default,
/// R's type 7); q in [0, 1].
double quantile(const std::vector<double>& sorted, double q);

/// The 0.975 quantile of Student's t with `dof` degrees of freedom (Boost.Math), dof >= 1.
double t975(std::int64_t dof);

/// A group's values described. NaN where a figure needs more values than there are:
/// the mean, median and range need one, sd and the t interval two.
struct Description {
  std::size_t n = 0;
  double mean, sd, median;
  double mean_low, mean_high;      ///< mean -+ t975(n - 1) sd / sqrt(n)
  double median_low, median_high;  ///< 2.5 and 97.5 % quantiles of kBootstrapResamples resampled medians
  double range_low, range_high;    ///< 2.5 and 97.5 % quantiles of the values themselves
};
/// `values` in any order; `group` keys the bootstrap's draws (none without `bootstrap`:
/// median_low and median_high stay NaN).
Description describe(std::vector<double> values, std::uint64_t group, bool bootstrap = true);

/// The medians of `resamples` bootstrap resamples of `sorted` (ascending), in draw order:
/// each resample's n indices floor(u n), u from splitmix64 seeded with kBootstrapSeed + group.
std::vector<double> bootstrap_medians(const std::vector<double>& sorted, std::uint64_t group,
                                      int resamples = kBootstrapResamples);

/// The Wilson score interval of k successes in n trials at 95 % (z = 1.959963984540054);
/// (0, 1) when n is 0.
std::pair<double, double> wilson(std::int64_t k, std::int64_t n);

/// McNemar's exact test of paired outcomes: b pairs where only the first succeeded, c
/// where only the second: the two-sided p = min(1, 2 sum_{k <= min(b, c)} C(b + c, k) / 2^(b + c)).
/// 1 when b + c is 0.
double mcnemar_exact(std::int64_t b, std::int64_t c);

}  // namespace formation::detail::stats
