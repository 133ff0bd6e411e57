#include "anfis/report/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "anfis/core/util/error.h"

namespace anfis {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Published bounds are rounded to 4 decimals.
void ExpectInterval(const Interval& got, double lo, double hi) {
  EXPECT_NEAR(got.lo, lo, 0.5e-4);
  EXPECT_NEAR(got.hi, hi, 0.5e-4);
}

TEST(WilsonIntervalTest, NewcombesPublishedExamples) {
  // Newcombe, Statistics in Medicine 17 (1998) 857-872, Table I, method 3 (score, no continuity
  // correction), 95 %.
  ExpectInterval(WilsonInterval(81, 263), 0.2553, 0.3662);
  ExpectInterval(WilsonInterval(15, 148), 0.0624, 0.1605);
  ExpectInterval(WilsonInterval(0, 20), 0.0, 0.1611);
  ExpectInterval(WilsonInterval(1, 29), 0.0061, 0.1718);
}

TEST(WilsonIntervalTest, TenTrialsByHand) {
  // 0/10: lo = 0, hi = z^2 / (n + z^2) = 3.8415 / 13.8415.
  const double z = 1.959963984540054;
  const Interval none = WilsonInterval(0, 10);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, z * z / (10.0 + z * z), 1e-15);
  ExpectInterval(none, 0.0, 0.2775);
  // 10/10 mirrors 0/10, with hi exactly 1.
  const Interval all = WilsonInterval(10, 10);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_NEAR(all.lo, 1.0 - none.hi, 1e-15);
  ExpectInterval(all, 0.7225, 1.0);
  // 5/10 is centred on 1/2: half = z / (1 + z^2/10) sqrt(1/40 + z^2/400).
  const Interval half = WilsonInterval(5, 10);
  EXPECT_NEAR(half.lo + half.hi, 1.0, 1e-15);
  EXPECT_NEAR(half.hi - 0.5, z / (1.0 + z * z / 10.0) * std::sqrt(0.025 + z * z / 400.0), 1e-15);
  ExpectInterval(half, 0.2366, 0.7634);
}

TEST(WilsonIntervalTest, NoTrialsIsTheWholeRangeAndZWidens) {
  const Interval unknown = WilsonInterval(0, 0);
  EXPECT_EQ(unknown.lo, 0.0);
  EXPECT_EQ(unknown.hi, 1.0);
  // z = 2.5758 (99 %) is wider than the default 95 %, which is wider than z = 1.
  const Interval i95 = WilsonInterval(81, 263);
  const Interval i99 = WilsonInterval(81, 263, 2.5758293035489);
  const Interval i68 = WilsonInterval(81, 263, 1.0);
  EXPECT_LT(i99.lo, i95.lo);
  EXPECT_GT(i99.hi, i95.hi);
  EXPECT_GT(i68.lo, i95.lo);
  EXPECT_LT(i68.hi, i95.hi);
  // Always inside [0, 1] and around p.
  for (long long n : {1LL, 2LL, 7LL, 1000LL}) {
    for (long long x = 0; x <= n; x += (n > 10 ? 97 : 1)) {
      const Interval i = WilsonInterval(x, n);
      const double p = static_cast<double>(x) / static_cast<double>(n);
      EXPECT_LE(0.0, i.lo);
      EXPECT_LE(i.lo, p);
      EXPECT_LE(p, i.hi);
      EXPECT_LE(i.hi, 1.0);
    }
  }
}

TEST(WilsonIntervalTest, RejectsImpossibleCounts) {
  EXPECT_THROW(WilsonInterval(-1, 10), Error);
  EXPECT_THROW(WilsonInterval(11, 10), Error);
  EXPECT_THROW(WilsonInterval(0, -1), Error);
  EXPECT_THROW(WilsonInterval(1, 10, 0.0), Error);
  EXPECT_THROW(WilsonInterval(1, 10, kNan), Error);
  try {
    WilsonInterval(11, 10);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "WilsonInterval");
    EXPECT_NE(e.what_only().find("[0, 10]"), std::string::npos) << e.what();
  }
}

TEST(QuantileTest, NearestRankOnSmallSets) {
  // Sorted: 15 20 35 40 50 (the textbook nearest-rank example).
  const std::vector<double> five = {40, 15, 50, 35, 20};
  EXPECT_EQ(Quantile(five, 0.0), 15);   // the minimum
  EXPECT_EQ(Quantile(five, 0.05), 15);  // ceil(0.25) = 1
  EXPECT_EQ(Quantile(five, 0.3), 20);   // ceil(1.5) = 2
  EXPECT_EQ(Quantile(five, 0.4), 20);   // 2 exactly
  EXPECT_EQ(Quantile(five, 0.5), 35);   // ceil(2.5) = 3
  EXPECT_EQ(Quantile(five, 0.9), 50);   // ceil(4.5) = 5
  EXPECT_EQ(Quantile(five, 1.0), 50);   // the maximum
  // An even count: the median is the lower middle value, never an average.
  EXPECT_EQ(Quantile({4, 1, 3, 2}, 0.5), 2);
  EXPECT_EQ(Quantile({4, 1, 3, 2}, 0.51), 3);
  EXPECT_EQ(Quantile({7.5}, 0.99), 7.5);
  EXPECT_EQ(Quantile({-2, -2, 5}, 0.6), -2);  // ceil(1.8) = 2
}

TEST(QuantileTest, DecimalLevelsPickTheRankTheyName) {
  // 0.07 * 100 = 7.000000000000001 and 0.14 * 100 = 14.000000000000002 in double: still ranks
  // 7 and 14, not 8 and 15.
  std::vector<double> hundred(100);
  for (int i = 0; i < 100; ++i) hundred[i] = i + 1;
  EXPECT_EQ(Quantile(hundred, 0.07), 7);
  EXPECT_EQ(Quantile(hundred, 0.14), 14);
  EXPECT_EQ(Quantile(hundred, 0.29), 29);
  EXPECT_EQ(Quantile(hundred, 0.291), 30);
  std::vector<double> ten(hundred.begin(), hundred.begin() + 10);
  EXPECT_EQ(Quantile(ten, 0.7), 7);
}

TEST(QuantileTest, EmptyIsNanAndBadInputThrows) {
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_THROW(Quantile({1, 2}, -0.01), Error);
  EXPECT_THROW(Quantile({1, 2}, 1.01), Error);
  EXPECT_THROW(Quantile({1, 2}, kNan), Error);
  EXPECT_THROW(Quantile({}, 2.0), Error);
  EXPECT_THROW(Quantile({1, kNan}, 0.5), Error);
  EXPECT_THROW(Quantile({1, kInf}, 0.5), Error);
}

TEST(SummarizeTest, TheQuantilesOfOneSample) {
  // 1 ... 200 s: median rank 100, p90 180, p95 190, p99 198.
  std::vector<double> delays_s;
  for (int i = 200; i >= 1; --i) delays_s.push_back(i);
  const Distribution d = Summarize(delays_s);
  EXPECT_EQ(d.n, 200u);
  EXPECT_EQ(d.median, 100);
  EXPECT_EQ(d.p90, 180);
  EXPECT_EQ(d.p95, 190);
  EXPECT_EQ(d.p99, 198);
  EXPECT_EQ(d.max, 200);
  const Distribution three = Summarize({0.5, 3.0, 1.5});
  EXPECT_EQ(three.n, 3u);
  EXPECT_EQ(three.median, 1.5);
  EXPECT_EQ(three.p90, 3.0);
  EXPECT_EQ(three.max, 3.0);
}

TEST(SummarizeTest, EmptySampleAndNonFiniteValues) {
  const Distribution d = Summarize({});
  EXPECT_EQ(d.n, 0u);
  EXPECT_TRUE(std::isnan(d.median));
  EXPECT_TRUE(std::isnan(d.p90));
  EXPECT_TRUE(std::isnan(d.p95));
  EXPECT_TRUE(std::isnan(d.p99));
  EXPECT_TRUE(std::isnan(d.max));
  EXPECT_THROW(Summarize({1.0, -kInf}), Error);
}

}  // namespace
}  // namespace anfis
