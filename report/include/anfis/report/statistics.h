// Summary statistics for evaluation reports: a confidence interval for a detection (or false
// alarm) rate, and quantiles of a sample such as alarm delays.
//
// WilsonInterval is the Wilson score interval for a binomial proportion p = successes / trials
// (Wilson 1927; Newcombe 1998, method 3):
//   centre = (p + z^2 / (2 n)) / (1 + z^2 / n)
//   half   = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / (4 n^2))
// It stays inside [0, 1] and is not degenerate at p = 0 or 1 (unlike the Wald interval p +- z
// sqrt(p (1 - p) / n)): 0 of 10 detected gives [0, 0.2775] at 95 %. The default z is the two-sided
// 95 % normal quantile.
//
// Quantile uses one definition, the nearest rank: with the n values sorted ascending,
// v_(1) <= ... <= v_(n), the q-quantile is v_(k) with k = max(1, ceil(q n)). It is always one of
// the sample's values (no interpolation), q = 0 gives the minimum and q = 1 the maximum; the
// median of {1, 2, 3, 4} is 2. q n is taken as the nearest integer when it lies within 1e-9
// (relative) of one, so that a decimal q that binary cannot hold exactly picks the rank it names:
// 0.07 * 100 is 7.000000000000001 in double, and the rank is 7, not 8.
//
// Errors: anfis::Error (where = the function's name) for arguments outside the stated domains.
// Units: whatever the values carry (s for delays); rates are fractions in [0, 1], not %.
#pragma once

#include <cstddef>
#include <vector>

namespace anfis {

// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

// The Wilson score interval of successes / trials at normal quantile z (> 0, finite). trials = 0
// gives [0, 1] (nothing is known); 0 successes give lo = 0 and trials successes give hi = 1
// exactly. Throws Error when trials < 0, successes is outside [0, trials] or z is not > 0.
Interval WilsonInterval(long long successes, long long trials, double z = 1.959963984540054);

// The nearest-rank q-quantile of `values` (see above), q in [0, 1]. NaN for an empty vector.
// Throws Error for q outside [0, 1] (or NaN) and for a non-finite value.
double Quantile(std::vector<double> values, double q);

// A sample in a few numbers, each a nearest-rank Quantile (median = q 0.5, p90 = q 0.9, ...,
// max = q 1). An empty sample has n = 0 and NaN everywhere else.
struct Distribution {
  std::size_t n = 0;
  double median = 0.0;
  double p90 = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

// The Distribution of `values`; throws Error for a non-finite value.
Distribution Summarize(const std::vector<double>& values);

}  // namespace anfis
