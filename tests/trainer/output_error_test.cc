// Output-error refinement (trainer/output_error.h): exact sensitivities through the recurrence,
// free-run improvement over series-parallel training on a noisy tank, selection and determinism.
#include "anfis/trainer/output_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "anfis/trainer/hybrid_trainer.h"
#include "anfis/trainer/initialization.h"
#include "anfis/trainer/premise.h"

namespace anfis::trainer {
namespace {

// A single tank, 1 s samples: h[k] = h[k-1] + 0.01 u[k-1] - 0.05 sqrt(h[k-1]) (cm, %), u a
// staircase in [10, 30] %, measured with Gaussian noise of `noise_cm`. Series-parallel rows:
// x = (h_measured[k-1], u[k-1]), y = h_measured[k]; `truth` holds the noise-free h[k].
struct Tank {
  Dataset data;
  std::vector<double> truth;
};

Tank SimulateTank(uint64_t seed, size_t rows, double noise_cm) {
  Random rng(seed);
  Tank t;
  t.data.input_names = {"self[k-1]", "u[k-1]"};
  t.data.output_name = "h";
  t.data.x.resize(static_cast<Eigen::Index>(rows), 2);
  t.data.y.resize(static_cast<Eigen::Index>(rows));
  double h = 16.0, u = 20.0;
  double measured_prev = h + noise_cm * rng.Normal();
  for (size_t k = 0; k < rows; ++k) {
    if (k % 200 == 0) u = rng.Uniform(10.0, 30.0);
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    t.data.x(r, 0) = measured_prev;
    t.data.x(r, 1) = u;
    h = h + 0.01 * u - 0.05 * std::sqrt(std::max(h, 0.0));
    const double measured = h + noise_cm * rng.Normal();
    t.data.y(r) = measured;
    t.truth.push_back(h);
    measured_prev = measured;
  }
  return t;
}

OutputErrorProblem WholeProblem(const Dataset& data) {
  OutputErrorProblem p;
  p.data = &data;
  p.recurrent = {{0, 1}};
  p.trajectories = {{0, data.num_samples()}};
  return p;
}

AnfisModel SeriesParallelModel(const Dataset& train, const Dataset& check, int iterations = 10,
                               double ridge = 1e-12) {
  ScatterOptions scatter;
  scatter.subclust.radii = {0.6};
  scatter.least_squares.relative_ridge = ridge;
  scatter.least_squares.method = LeastSquaresMethod::kNormalEquations;
  AnfisModel model = InitScatter(train, scatter);
  TrainOptions options;
  options.max_iterations = iterations;
  options.least_squares = scatter.least_squares;
  TrainHybrid(train, &check, options, &model);
  return model;
}

double RmseAgainst(const std::vector<double>& estimate, const std::vector<double>& reference) {
  double s = 0.0;
  for (size_t k = 0; k < estimate.size(); ++k) {
    const double e = estimate[k] - reference[k];
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(estimate.size()));
}

TEST(OutputErrorJacobian, MatchesCentralDifferencesThroughTheRecurrence) {
  const Tank tank = SimulateTank(3, 300, 0.2);
  const Tank check = SimulateTank(4, 300, 0.2);
  // A ridge keeps the consequents moderate: without it, rules that barely fire get cancelling
  // consequents of ~1e7, sensitivities of ~1e4 after 40 steps, and a central difference that only
  // converges below h = 1e-8.
  AnfisModel model = SeriesParallelModel(tank.data, check.data, 3, 1e-4);
  OutputErrorProblem problem = WholeProblem(tank.data);
  OutputErrorOptions options;
  // Windows of 40 rows: long enough for the fed-back sensitivities to dominate, short enough
  // that a central difference stays in the linear regime.
  options.window_samples = 40;
  Eigen::VectorXd r;
  RowMatrix j;
  OutputErrorJacobian(model, problem, options, &r, &j);
  ASSERT_EQ(r.size(), 300);
  const std::vector<size_t> slots = PremiseSlots(model);
  const size_t premise = slots.size();
  ASSERT_EQ(static_cast<size_t>(j.cols()), premise + model.consequents().size());

  double worst = 0.0;
  for (Eigen::Index p = 0; p < j.cols(); ++p) {
    auto residuals_at = [&](double delta) {
      AnfisModel m = model;
      const size_t q = static_cast<size_t>(p);
      if (q < premise) {
        m.mutable_mf_params()[slots[q]] += delta;
      } else {
        m.mutable_consequents()[q - premise] += delta;
      }
      Eigen::VectorXd rr;
      RowMatrix jj;
      OutputErrorJacobian(m, problem, options, &rr, &jj);
      return rr;
    };
    const double h = 1e-7;
    const Eigen::VectorXd fd = (residuals_at(h) - residuals_at(-h)) / (2 * h);
    const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
    worst = std::max(worst, (fd - j.col(p)).cwiseAbs().maxCoeff() / scale);
  }
  EXPECT_LT(worst, 1e-5);

  // Every window restarts the recurrence from the log: the sensitivity grows inside a window
  // (row 39 carries 39 fed-back steps) and falls back at the start of the next (row 40).
  EXPECT_GT(j.row(39).norm(), 2.0 * j.row(40).norm());
}

TEST(RefineOutputError, RemovesTheFreeRunBiasOfSeriesParallelTrainingOnNoisyLevels) {
  const Tank tank = SimulateTank(11, 4000, 0.5);
  const Tank check = SimulateTank(12, 2000, 0.5);
  const Tank test = SimulateTank(13, 3000, 0.5);
  AnfisModel model = SeriesParallelModel(tank.data, check.data, 10, 1e-6);

  const OutputErrorProblem train_problem = WholeProblem(tank.data);
  const OutputErrorProblem check_problem = WholeProblem(check.data);
  const OutputErrorProblem test_problem = WholeProblem(test.data);
  std::vector<double> before;
  ASSERT_TRUE(RunFree(model, test_problem, 0, -10, 70, &before));
  const double rmse_before = RmseAgainst(before, test.truth);

  OutputErrorOptions options;
  options.window_samples = 400;
  options.max_iterations = 40;
  const OutputErrorSummary summary =
      RefineOutputError(train_problem, &check_problem, options, &model);
  std::vector<double> after;
  ASSERT_TRUE(RunFree(model, test_problem, 0, -10, 70, &after));
  const double rmse_after = RmseAgainst(after, test.truth);

  // Series-parallel training on a noisy recurrent input drifts in free run; the output-error fit
  // follows the true level on an unseen log to well under the noise level.
  EXPECT_LT(rmse_after, 0.6 * rmse_before) << rmse_before << " -> " << rmse_after;
  EXPECT_LT(rmse_after, 0.3);
  EXPECT_LE(summary.best_check_rmse, summary.initial_check_rmse);
  EXPECT_GT(summary.best_iteration, 0);
  ASSERT_FALSE(summary.iterations.empty());
  EXPECT_EQ(summary.iterations.front().iteration, 0);
  EXPECT_EQ(summary.num_residuals, 4000u);
  // The returned model is the one the summary calls best: its checking free run matches.
  EXPECT_NEAR(FreeRunRmse(model, check_problem, 0, -10, 70), summary.best_check_rmse, 1e-12);
}

TEST(RefineOutputError, StartOffsetsTeachConvergenceFromAWrongInitialEstimate) {
  const Tank tank = SimulateTank(61, 3000, 0.3);
  const Tank check = SimulateTank(62, 1500, 0.3);
  const AnfisModel start = SeriesParallelModel(tank.data, check.data, 10, 1e-6);
  const OutputErrorProblem train_problem = WholeProblem(tank.data);
  const OutputErrorProblem check_problem = WholeProblem(check.data);
  OutputErrorOptions options;
  options.window_samples = 300;
  options.max_iterations = 30;
  options.start_offsets = {-6.0, 6.0};
  AnfisModel model = start;
  const OutputErrorSummary summary =
      RefineOutputError(train_problem, &check_problem, options, &model);
  EXPECT_EQ(summary.num_residuals, 3u * 3000u);  // every window from the level and +-6 cm
  // The copies really start off the level: the first residual of the -6 cm copy of window 0 is
  // F(level - 6) - y, about dF/dself * 6 cm (dF/dself ~ 1 for a tank) below the unperturbed one.
  Eigen::VectorXd r;
  RowMatrix j;
  OutputErrorJacobian(model, train_problem, options, &r, &j);
  ASSERT_EQ(r.size(), 9000);
  EXPECT_NEAR(r(3000) - r(0), -6.0, 0.5);
  EXPECT_NEAR(r(6000) - r(0), 6.0, 0.5);

  // Started 6 cm off on an unseen log, the observer converges to the true level: 400 samples
  // later its error is a small part of the initial one.
  for (double off : {-6.0, 6.0}) {
    Dataset shifted = check.data;
    shifted.x(0, 0) += off;
    std::vector<double> estimate;
    ASSERT_TRUE(RunFree(model, WholeProblem(shifted), 0, -10, 70, &estimate));
    EXPECT_NEAR(estimate[0] - check.truth[0], off, 2.0);
    double late = 0.0;
    for (size_t k = 400; k < 500; ++k)
      late = std::max(late, std::fabs(estimate[k] - check.truth[k]));
    EXPECT_LT(late, 1.0) << "offset " << off;
  }
  // Invalid offsets are refused before any work.
  options.start_offsets = {std::numeric_limits<double>::infinity()};
  EXPECT_THROW(RefineOutputError(train_problem, nullptr, options, &model), Error);
}

TEST(RefineOutputError, IsBitIdenticalForAnyThreadCount) {
  const Tank tank = SimulateTank(21, 1500, 0.3);
  const Tank check = SimulateTank(22, 800, 0.3);
  const AnfisModel start = SeriesParallelModel(tank.data, check.data);
  const OutputErrorProblem train_problem = WholeProblem(tank.data);
  const OutputErrorProblem check_problem = WholeProblem(check.data);
  OutputErrorOptions options;
  options.window_samples = 300;
  options.max_iterations = 5;
  AnfisModel one = start, two = start;
  options.num_threads = 1;
  RefineOutputError(train_problem, &check_problem, options, &one);
  options.num_threads = 2;
  RefineOutputError(train_problem, &check_problem, options, &two);
  EXPECT_EQ(one.mf_params(), two.mf_params());
  EXPECT_EQ(one.consequents(), two.consequents());
}

TEST(RefineOutputError, StridedWindowsCapTheResiduals) {
  const Tank tank = SimulateTank(31, 3000, 0.3);
  AnfisModel model = SeriesParallelModel(tank.data, SimulateTank(32, 500, 0.3).data);
  OutputErrorOptions options;
  options.window_samples = 100;
  options.max_residuals = 1000;
  options.max_iterations = 2;
  const OutputErrorSummary summary =
      RefineOutputError(WholeProblem(tank.data), nullptr, options, &model);
  EXPECT_EQ(summary.num_residuals, 1000u);
  EXPECT_TRUE(std::isnan(summary.best_check_rmse));
  EXPECT_LE(summary.best_train_rmse, summary.initial_train_rmse);
}

TEST(FreeRun, AnUnstableModelDivergesInTheCheckingFormAndSaturatesInTraining) {
  const Tank tank = SimulateTank(41, 600, 0.1);
  AnfisModel model = AnfisModel::Scatter({{"self[k-1]", "", 0}, {"u[k-1]", "", 0}}, 1);
  model.set_name("unstable");
  model.set_output("h");
  model.set_scaling(0, 0.0, 1.0);
  model.set_scaling(1, 0.0, 1.0);
  model.set_consequent(0, {1.05, 0.0}, 0.5);  // h[k] = 1.05 h[k-1] + 0.5: grows without bound
  const OutputErrorProblem problem = WholeProblem(tank.data);
  std::vector<double> estimate;
  EXPECT_FALSE(RunFree(model, problem, 0, -10, 70, &estimate));
  EXPECT_TRUE(std::isnan(estimate.back()));
  EXPECT_TRUE(std::isfinite(estimate.front()));
  EXPECT_EQ(FreeRunRmse(model, problem, 0, -10, 70), std::numeric_limits<double>::infinity());

  Eigen::VectorXd r;
  RowMatrix j;
  OutputErrorJacobian(model, problem, OutputErrorOptions{}, &r, &j);
  EXPECT_TRUE(r.allFinite());
  EXPECT_TRUE(j.allFinite());
  // Saturated at 70 cm late in the run: a zero Jacobian row there.
  EXPECT_EQ(j.row(599).norm(), 0.0);

  // The refinement starts from the saturated residuals and still returns a usable model.
  OutputErrorOptions options;
  options.max_iterations = 15;
  AnfisModel refined = model;
  const OutputErrorSummary summary = RefineOutputError(problem, &problem, options, &refined);
  EXPECT_EQ(summary.initial_check_rmse, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isfinite(summary.best_check_rmse)) << summary.termination;
  EXPECT_TRUE(RunFree(refined, problem, 0, -10, 70, &estimate));
}

TEST(RefineOutputError, RejectsBadProblemsAndOptionsBeforeAnyWork) {
  const Tank tank = SimulateTank(51, 300, 0.1);
  AnfisModel model = SeriesParallelModel(tank.data, tank.data);
  OutputErrorProblem problem = WholeProblem(tank.data);
  OutputErrorOptions options;
  options.window_samples = 1;
  EXPECT_THROW(RefineOutputError(problem, nullptr, options, &model), Error);
  options = {};
  OutputErrorProblem no_self = problem;
  no_self.recurrent.clear();
  EXPECT_THROW(RefineOutputError(no_self, nullptr, options, &model), Error);
  OutputErrorProblem past_end = problem;
  past_end.trajectories = {{100, 201}};
  EXPECT_THROW(RefineOutputError(past_end, nullptr, options, &model), Error);
  OutputErrorProblem overlap = problem;
  overlap.trajectories = {{0, 100}, {50, 100}};
  EXPECT_THROW(RefineOutputError(overlap, nullptr, options, &model), Error);
  OutputErrorProblem bad_lag = problem;
  bad_lag.recurrent = {{0, 0}};
  EXPECT_THROW(RefineOutputError(bad_lag, nullptr, options, &model), Error);
  Dataset nan_data = tank.data;
  nan_data.x(7, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RefineOutputError(WholeProblem(nan_data), nullptr, options, &model), Error);
}

}  // namespace
}  // namespace anfis::trainer
