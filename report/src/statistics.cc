#include "anfis/report/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis {
namespace {

void CheckQuantileLevel(double q, const char* where) {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw Error(where, "the quantile level q must be in [0, 1], not " + FormatShortest(q));
  }
}

void CheckFinite(const std::vector<double>& values, const char* where) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw Error(where, "value " + std::to_string(i) + " is " + FormatShortest(values[i]) +
                             "; every value must be finite");
    }
  }
}

// The nearest-rank quantile of a sorted, non-empty sample.
double SortedQuantile(const std::vector<double>& sorted, double q) {
  const double n = static_cast<double>(sorted.size());
  double rank = q * n;
  const double nearest = std::round(rank);
  if (std::fabs(rank - nearest) <= 1e-9 * std::max(1.0, rank)) rank = nearest;
  const auto k = static_cast<std::size_t>(std::max(1.0, std::ceil(rank)));
  return sorted[std::min(k, sorted.size()) - 1];
}

}  // namespace

Interval WilsonInterval(long long successes, long long trials, double z) {
  if (trials < 0) {
    throw Error("WilsonInterval", "trials must be >= 0, not " + std::to_string(trials));
  }
  if (successes < 0 || successes > trials) {
    throw Error("WilsonInterval", "successes must be in [0, trials] = [0, " +
                                      std::to_string(trials) + "], not " +
                                      std::to_string(successes));
  }
  if (!(std::isfinite(z) && z > 0.0)) {
    throw Error("WilsonInterval", "z must be finite and > 0, not " + FormatShortest(z));
  }
  if (trials == 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  // The bounds at p = 0 and p = 1 are exact in theory; rounding must not move them off 0 or 1.
  const double lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  const double hi = successes == trials ? 1.0 : std::min(1.0, centre + half);
  return {lo, hi};
}

double Quantile(std::vector<double> values, double q) {
  CheckQuantileLevel(q, "Quantile");
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  CheckFinite(values, "Quantile");
  std::sort(values.begin(), values.end());
  return SortedQuantile(values, q);
}

Distribution Summarize(const std::vector<double>& values) {
  CheckFinite(values, "Summarize");
  Distribution d;
  d.n = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    d.median = d.p90 = d.p95 = d.p99 = d.max = nan;
    return d;
  }
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  d.median = SortedQuantile(sorted, 0.5);
  d.p90 = SortedQuantile(sorted, 0.9);
  d.p95 = SortedQuantile(sorted, 0.95);
  d.p99 = SortedQuantile(sorted, 0.99);
  d.max = sorted.back();
  return d;
}

}  // namespace anfis
