// Structure search (trainer/structure_search.h): DIRECT-L over quantised and integer variables
// with memoised evaluations, the parsimony penalty, failed candidates, determinism, exceptions
// from evaluate(), validation and rounding.
#include "anfis/trainer/structure_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "anfis/core/util/error.h"

namespace anfis::trainer {
namespace {

using Evaluate = std::function<StructureEvaluation(const StructurePoint&)>;

SearchVariable Continuous(const std::string& name, double lower, double upper, double step) {
  SearchVariable v;
  v.name = name;
  v.lower = lower;
  v.upper = upper;
  v.step = step;
  return v;
}

SearchVariable Integer(const std::string& name, double lower, double upper) {
  SearchVariable v;
  v.name = name;
  v.lower = lower;
  v.upper = upper;
  v.integer = true;
  return v;
}

// True when v = lower + k * step for an integer k (up to rounding of the product).
bool OnGrid(double v, double lower, double step) {
  const double k = (v - lower) / step;
  return std::fabs(k - std::round(k)) < 1e-9;
}

// Index of the lowest objective among the successful candidates, recomputed from `objective`;
// ties go to the earlier one. -1 when none succeeded.
template <typename Objective>
int ExpectedBest(const std::vector<SearchCandidate>& candidates, Objective objective) {
  int best = -1;
  double best_j = 0.0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (!candidates[i].evaluation.ok) continue;
    const double j = objective(candidates[i].point);
    if (best < 0 || j < best_j) {
      best = static_cast<int>(i);
      best_j = j;
    }
  }
  return best;
}

// 1-D quadratic error over a 0.01 grid: the search finds the minimum, stays on the grid and
// never evaluates a structure twice.
TEST(StructureSearchTest, QuadraticOnGridFindsMinimumWithoutRepeatedEvaluations) {
  const std::vector<SearchVariable> space = {Continuous("radius", 0.1, 0.9, 0.01)};
  std::map<StructurePoint, int> calls_per_point;
  int calls = 0;
  const Evaluate evaluate = [&](const StructurePoint& p) {
    ++calls;
    ++calls_per_point[p];
    StructureEvaluation e;
    e.error = (p[0] - 0.37) * (p[0] - 0.37);
    e.parameters = 10;
    e.rules = 3;
    return e;
  };
  StructureSearchOptions options;
  options.max_evaluations = 30;
  options.parsimony_per_parameter = 1e-4;
  std::vector<int> progress_indices;
  options.progress = [&](const SearchCandidate& c) { progress_indices.push_back(c.index); };

  const StructureSearchSummary s = SearchStructure(space, evaluate, options);

  ASSERT_FALSE(s.candidates.empty());
  EXPECT_EQ(calls, static_cast<int>(s.candidates.size()));
  for (const auto& [point, n] : calls_per_point) EXPECT_EQ(n, 1) << point[0];
  EXPECT_EQ(s.nlopt_evaluations, static_cast<int>(s.candidates.size()) + s.repeats);
  EXPECT_LE(s.nlopt_evaluations, options.max_evaluations);
  EXPECT_EQ(s.termination, "maximum evaluations reached");
  ASSERT_EQ(progress_indices.size(), s.candidates.size());
  for (size_t i = 0; i < s.candidates.size(); ++i) {
    const SearchCandidate& c = s.candidates[i];
    EXPECT_EQ(c.index, static_cast<int>(i));
    EXPECT_EQ(progress_indices[i], static_cast<int>(i));
    ASSERT_EQ(c.point.size(), 1u);
    EXPECT_TRUE(OnGrid(c.point[0], 0.1, 0.01)) << c.point[0];
    EXPECT_GE(c.point[0], 0.1);
    EXPECT_LE(c.point[0], 0.9);
    EXPECT_EQ(c.evaluation.rules, 3u);
    EXPECT_GE(c.time_s, 0.0);
    // J = error + 1e-4 * 10 parameters.
    EXPECT_NEAR(c.objective, (c.point[0] - 0.37) * (c.point[0] - 0.37) + 1e-3, 1e-15);
  }
  const SearchCandidate* best = s.Best();
  ASSERT_NE(best, nullptr);
  EXPECT_EQ(s.best, ExpectedBest(s.candidates, [](const StructurePoint& p) {
              return (p[0] - 0.37) * (p[0] - 0.37);
            }));
  EXPECT_NEAR(best->point[0], 0.37, 0.02 + 1e-12);
  EXPECT_GE(s.total_time_s, 0.0);
}

// Error of a recurrent model that improves a little with every extra lag, while its parameter
// count grows with the lag; the radius adds a small bowl with its minimum at 0.5.
double LagError(const StructurePoint& p) {
  const double lags = p[0];
  const double radius = p[1];
  return 0.1 + 0.02 / lags + 1e-3 * (radius - 0.5) * (radius - 0.5);
}
size_t LagParameters(const StructurePoint& p) { return 20 * static_cast<size_t>(p[0]); }

StructureSearchSummary SearchLags(double penalty) {
  const std::vector<SearchVariable> space = {Integer("sensor_lags", 1, 4),
                                             Continuous("radius", 0.2, 0.8, 0.05)};
  const Evaluate evaluate = [](const StructurePoint& p) {
    StructureEvaluation e;
    e.error = LagError(p);
    e.parameters = LagParameters(p);
    e.rules = 4;
    return e;
  };
  StructureSearchOptions options;
  options.max_evaluations = 60;
  options.parsimony_per_parameter = penalty;
  return SearchStructure(space, evaluate, options);
}

// Without a penalty the deepest lag wins by its marginally lower error; with 1e-3 per parameter
// each extra lag costs 0.02 against at most 0.015 of error gained, so one lag wins.
TEST(StructureSearchTest, ParsimonyPenaltyPrefersTheSmallerStructure) {
  for (const double penalty : {0.0, 1e-3}) {
    const StructureSearchSummary s = SearchLags(penalty);
    ASSERT_FALSE(s.candidates.empty());
    bool has_lag[5] = {false, false, false, false, false};
    for (const SearchCandidate& c : s.candidates) {
      ASSERT_EQ(c.point.size(), 2u);
      EXPECT_EQ(c.point[0], std::round(c.point[0]));
      ASSERT_GE(c.point[0], 1.0);
      ASSERT_LE(c.point[0], 4.0);
      has_lag[static_cast<int>(c.point[0])] = true;
      EXPECT_TRUE(OnGrid(c.point[1], 0.2, 0.05)) << c.point[1];
      EXPECT_NEAR(c.objective,
                  LagError(c.point) + penalty * static_cast<double>(LagParameters(c.point)), 1e-15);
    }
    // The winner had to beat structures of other depths that were actually evaluated.
    ASSERT_TRUE(has_lag[penalty == 0.0 ? 4 : 1]);
    ASSERT_GE(has_lag[1] + has_lag[2] + has_lag[3] + has_lag[4], 3);
    const int expected = ExpectedBest(s.candidates, [&](const StructurePoint& p) {
      return LagError(p) + penalty * static_cast<double>(LagParameters(p));
    });
    EXPECT_EQ(s.best, expected) << "penalty " << penalty;
    ASSERT_NE(s.Best(), nullptr);
    EXPECT_EQ(s.Best()->point[0], penalty == 0.0 ? 4.0 : 1.0) << "penalty " << penalty;
    EXPECT_EQ(s.nlopt_evaluations, static_cast<int>(s.candidates.size()) + s.repeats);
  }
}

// Failed structures (ok = false, or a non-finite error) around the true optimum are never chosen.
TEST(StructureSearchTest, FailedCandidatesAreNeverChosen) {
  const std::vector<SearchVariable> space = {Continuous("radius", 0.1, 0.9, 0.01)};
  auto fails = [](double v) { return v > 0.3 && v < 0.45; };
  const Evaluate evaluate = [&](const StructurePoint& p) {
    StructureEvaluation e;
    e.parameters = 5;
    if (fails(p[0])) {
      e.ok = p[0] > 0.4;  // ok but NaN above 0.4: also a failure
      e.error = e.ok ? std::numeric_limits<double>::quiet_NaN() : 0.0;
      e.note = "diverged";
    } else {
      e.error = (p[0] - 0.37) * (p[0] - 0.37);
    }
    return e;
  };
  StructureSearchOptions options;
  options.max_evaluations = 30;
  // Below every real objective: the failures must still lose.
  options.failure_objective = -1.0;
  const StructureSearchSummary s = SearchStructure(space, evaluate, options);

  int failures = 0;
  for (const SearchCandidate& c : s.candidates) {
    if (fails(c.point[0])) {
      ++failures;
      EXPECT_FALSE(c.evaluation.ok) << c.point[0];
      EXPECT_EQ(c.objective, -1.0);
      EXPECT_NE(c.evaluation.note.find("diverged"), std::string::npos);
    } else {
      EXPECT_TRUE(c.evaluation.ok) << c.point[0];
    }
  }
  EXPECT_GT(failures, 0) << "the search should have probed the failing band";
  ASSERT_NE(s.Best(), nullptr);
  EXPECT_TRUE(s.Best()->evaluation.ok);
  EXPECT_FALSE(fails(s.Best()->point[0]));
  EXPECT_EQ(s.best, ExpectedBest(s.candidates, [](const StructurePoint& p) {
              return (p[0] - 0.37) * (p[0] - 0.37);
            }));
}

TEST(StructureSearchTest, AllFailingGivesNoBest) {
  const std::vector<SearchVariable> space = {Integer("mfs", 2, 9),
                                             Continuous("radius", 0.2, 0.8, 0.1)};
  int calls = 0;
  const Evaluate evaluate = [&](const StructurePoint&) {
    ++calls;
    StructureEvaluation e;
    e.ok = false;
    e.note = "diverged";
    return e;
  };
  StructureSearchOptions options;
  options.max_evaluations = 20;
  const StructureSearchSummary s = SearchStructure(space, evaluate, options);
  EXPECT_EQ(s.best, -1);
  EXPECT_EQ(s.Best(), nullptr);
  EXPECT_EQ(calls, static_cast<int>(s.candidates.size()));
  EXPECT_GT(calls, 1);
  for (const SearchCandidate& c : s.candidates) EXPECT_EQ(c.objective, options.failure_objective);
}

// A flat objective: every candidate ties, and the first one evaluated is the best.
TEST(StructureSearchTest, TiesGoToTheEarlierCandidate) {
  const std::vector<SearchVariable> space = {Integer("mfs", 2, 9),
                                             Continuous("radius", 0.2, 0.8, 0.1)};
  const Evaluate evaluate = [](const StructurePoint&) {
    StructureEvaluation e;
    e.error = 0.25;
    e.parameters = 40;
    return e;
  };
  StructureSearchOptions options;
  options.max_evaluations = 15;
  options.parsimony_per_parameter = 1e-3;
  const StructureSearchSummary s = SearchStructure(space, evaluate, options);
  ASSERT_GT(s.candidates.size(), 1u);
  for (const SearchCandidate& c : s.candidates) EXPECT_EQ(c.objective, 0.25 + 40 * 1e-3);
  EXPECT_EQ(s.best, 0);
}

TEST(StructureSearchTest, TwoRunsGiveIdenticalCandidates) {
  const StructureSearchSummary a = SearchLags(1e-4);
  const StructureSearchSummary b = SearchLags(1e-4);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].point, b.candidates[i].point) << i;
    EXPECT_EQ(a.candidates[i].objective, b.candidates[i].objective) << i;
    EXPECT_EQ(a.candidates[i].index, b.candidates[i].index) << i;
  }
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.repeats, b.repeats);
  EXPECT_EQ(a.nlopt_evaluations, b.nlopt_evaluations);
  EXPECT_EQ(a.termination, b.termination);
}

struct TrainingAborted {
  int at_call;
};

// The exception leaves through NLopt's C code untouched: same type, no further evaluations.
TEST(StructureSearchTest, ExceptionFromEvaluatePropagates) {
  const std::vector<SearchVariable> space = {Continuous("radius", 0.1, 0.9, 0.01)};
  StructureSearchOptions options;
  options.max_evaluations = 30;
  int calls = 0;
  const Evaluate throws_std = [&](const StructurePoint& p) {
    if (++calls == 3) throw std::runtime_error("out of memory in training");
    StructureEvaluation e;
    e.error = p[0];
    return e;
  };
  EXPECT_THROW(SearchStructure(space, throws_std, options), std::runtime_error);
  EXPECT_EQ(calls, 3);

  calls = 0;
  const Evaluate throws_other = [&](const StructurePoint& p) {
    if (++calls == 2) throw TrainingAborted{calls};
    StructureEvaluation e;
    e.error = p[0];
    return e;
  };
  try {
    SearchStructure(space, throws_other, options);
    ADD_FAILURE() << "no exception";
  } catch (const TrainingAborted& e) {
    EXPECT_EQ(e.at_call, 2);
  }
  EXPECT_EQ(calls, 2);

  // From the progress callback too, and with every variable fixed (no NLopt at all).
  calls = 100;  // throws_std stays quiet
  options.progress = [](const SearchCandidate& c) {
    if (c.index == 1) throw std::logic_error("stop");
  };
  EXPECT_THROW(SearchStructure(space, throws_std, options), std::logic_error);
  const std::vector<SearchVariable> fixed = {Integer("lags", 2, 2)};
  calls = 2;
  EXPECT_THROW(SearchStructure(fixed, throws_std, StructureSearchOptions{}), std::runtime_error);
}

// Each invalid space or option throws anfis::Error naming the culprit, before any evaluation.
TEST(StructureSearchTest, InvalidSpacesAndOptionsThrowBeforeEvaluating) {
  int calls = 0;
  const Evaluate evaluate = [&](const StructurePoint&) {
    ++calls;
    return StructureEvaluation{};
  };
  const StructureSearchOptions ok_options;
  struct BadSpace {
    std::vector<SearchVariable> space;
    std::string mentions;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<BadSpace> bad = {
      {{Continuous("", 0.1, 0.9, 0.01)}, "empty name"},
      {{Continuous("radius", 0.1, 0.9, 0.01), Integer("radius", 1, 3)}, "'radius'"},
      {{Continuous("radius", 0.9, 0.1, 0.01)}, "'radius'"},
      {{Continuous("radius", 0.1, inf, 0.01)}, "'radius'"},
      {{Integer("lags", 1.5, 4)}, "'lags'"},
      {{Integer("lags", 1, 4.2)}, "'lags'"},
      {{Continuous("radius", 0.1, 0.9, 0.0)}, "'radius'"},
      {{Continuous("radius", 0.1, 0.9, -0.01)}, "'radius'"},
      {{Continuous("radius", 0.1, 0.9, std::nan(""))}, "'radius'"},
  };
  for (const BadSpace& b : bad) {
    std::string why;
    EXPECT_FALSE(IsValidSearchSpace(b.space, &why)) << b.mentions;
    EXPECT_NE(why.find(b.mentions), std::string::npos) << why;
    try {
      SearchStructure(b.space, evaluate, ok_options);
      ADD_FAILURE() << "accepted: " << b.mentions;
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), "structure search");
      EXPECT_NE(e.what_only().find(b.mentions), std::string::npos) << e.what();
    }
  }

  const std::vector<SearchVariable> good = {Continuous("radius", 0.1, 0.9, 0.01)};
  std::string why;
  EXPECT_TRUE(IsValidSearchSpace(good, &why)) << why;
  // A fixed continuous variable needs no step.
  EXPECT_TRUE(IsValidSearchSpace({Continuous("gain", 0.5, 0.5, 0.0)}, &why)) << why;

  struct BadOptions {
    StructureSearchOptions options;
    std::string mentions;
  };
  std::vector<BadOptions> bad_options(4);
  bad_options[0].options.max_evaluations = 0;
  bad_options[0].mentions = "max_evaluations";
  bad_options[1].options.parsimony_per_parameter = -1e-4;
  bad_options[1].mentions = "parsimony_per_parameter";
  bad_options[2].options.parsimony_per_parameter = std::nan("");
  bad_options[2].mentions = "parsimony_per_parameter";
  bad_options[3].options.failure_objective = inf;
  bad_options[3].mentions = "failure_objective";
  for (const BadOptions& b : bad_options) {
    EXPECT_FALSE(b.options.IsValid(&why)) << b.mentions;
    EXPECT_NE(why.find(b.mentions), std::string::npos) << why;
    try {
      SearchStructure(good, evaluate, b.options);
      ADD_FAILURE() << "accepted: " << b.mentions;
    } catch (const Error& e) {
      EXPECT_NE(e.what_only().find(b.mentions), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(ok_options.IsValid(&why)) << why;
  EXPECT_THROW(SearchStructure(good, Evaluate{}, ok_options), Error);
  EXPECT_EQ(calls, 0);
}

TEST(StructureSearchTest, RoundToStructureRoundsAndClamps) {
  const std::vector<SearchVariable> space = {Integer("lags", 1, 4),
                                             Continuous("radius", 0.1, 0.93, 0.05)};
  auto round = [&](double lags, double radius) { return RoundToStructure(space, {lags, radius}); };
  // 0.137: (0.137 - 0.1) / 0.05 = 0.74 -> 1 step -> 0.15.
  StructurePoint p = round(2.4, 0.137);
  EXPECT_EQ(p[0], 2.0);
  EXPECT_DOUBLE_EQ(p[1], 0.15);
  p = round(2.6, 0.174);  // 1.48 steps -> 1 -> 0.15
  EXPECT_EQ(p[0], 3.0);
  EXPECT_DOUBLE_EQ(p[1], 0.15);
  p = round(3.2, 0.33);  // 4.6 steps -> 5 -> 0.35
  EXPECT_EQ(p[0], 3.0);
  EXPECT_DOUBLE_EQ(p[1], 0.35);
  // Outside the box, and a grid point (0.95) above the upper bound 0.93: clamped.
  p = round(-3.0, 0.0);
  EXPECT_EQ(p[0], 1.0);
  EXPECT_EQ(p[1], 0.1);
  p = round(7.0, 0.93);
  EXPECT_EQ(p[0], 4.0);
  EXPECT_EQ(p[1], 0.93);
  // A value exactly on the grid stays there.
  p = round(4.0, 0.1 + 0.05 * 6);
  EXPECT_EQ(p[0], 4.0);
  EXPECT_DOUBLE_EQ(p[1], 0.4);
  EXPECT_THROW(RoundToStructure(space, {1.0}), Error);
  EXPECT_THROW(RoundToStructure(space, {1.0, std::nan("")}), Error);
}

// Fixed variables are not searched but appear, at their value, in every point.
TEST(StructureSearchTest, FixedVariablesStayFixed) {
  const std::vector<SearchVariable> space = {Integer("lags", 2, 2),
                                             Continuous("radius", 0.1, 0.9, 0.01),
                                             Continuous("gain", 0.5, 0.5, 0.0)};
  int calls = 0;
  const Evaluate evaluate = [&](const StructurePoint& p) {
    ++calls;
    StructureEvaluation e;
    e.error = (p[1] - 0.37) * (p[1] - 0.37) + p[0] * p[2];
    return e;
  };
  StructureSearchOptions options;
  options.max_evaluations = 30;
  const StructureSearchSummary s = SearchStructure(space, evaluate, options);
  ASSERT_FALSE(s.candidates.empty());
  for (const SearchCandidate& c : s.candidates) {
    ASSERT_EQ(c.point.size(), 3u);
    EXPECT_EQ(c.point[0], 2.0);
    EXPECT_EQ(c.point[2], 0.5);
  }
  ASSERT_NE(s.Best(), nullptr);
  EXPECT_NEAR(s.Best()->point[1], 0.37, 0.02 + 1e-12);
  EXPECT_EQ(calls, static_cast<int>(s.candidates.size()));

  // Everything fixed: one structure, evaluated once, whatever max_evaluations says.
  calls = 0;
  const std::vector<SearchVariable> all_fixed = {Integer("lags", 3, 3),
                                                 Continuous("gain", 0.25, 0.25, 0.0)};
  const Evaluate evaluate_fixed = [&](const StructurePoint& p) {
    ++calls;
    StructureEvaluation e;
    e.error = p[0] * p[1];
    return e;
  };
  const StructureSearchSummary one = SearchStructure(all_fixed, evaluate_fixed, options);
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(one.candidates.size(), 1u);
  EXPECT_EQ(one.candidates[0].point, (StructurePoint{3.0, 0.25}));
  EXPECT_EQ(one.best, 0);
  EXPECT_EQ(one.nlopt_evaluations, 1);
  EXPECT_EQ(one.repeats, 0);
}

}  // namespace
}  // namespace anfis::trainer
