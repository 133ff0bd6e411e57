// Hybrid learning (trainer/hybrid_trainer.h, premise.h): the analytic and autodiff premise
// gradients against a finite difference of the loss and each other, premise steps that lower the
// loss, selection of the best checking model, divergence handling, determinism across runs and
// thread counts, bad input.
#include "anfis/trainer/hybrid_trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "anfis/trainer/initialization.h"
#include "anfis/trainer/premise.h"

namespace anfis::trainer {
namespace {

using runtime::MembershipKind;

// y = sin(x1) + 0.5 cos(2 x2) + noise over [0, 3] x [0, 3]: smooth, clearly nonlinear.
Dataset Wave(size_t n, double noise, Random* rng) {
  Dataset d;
  d.input_names = {"x1", "x2"};
  d.output_name = "y";
  d.x.resize(static_cast<Eigen::Index>(n), 2);
  d.y.resize(static_cast<Eigen::Index>(n));
  for (Eigen::Index k = 0; k < d.x.rows(); ++k) {
    d.x(k, 0) = rng->Uniform(0.0, 3.0);
    d.x(k, 1) = rng->Uniform(0.0, 3.0);
    d.y(k) = std::sin(d.x(k, 0)) + 0.5 * std::cos(2.0 * d.x(k, 1)) + noise * rng->Normal();
  }
  return d;
}

// The loss 0.5 sum (y_hat - y)^2 through AnfisModel::Evaluate (the double forward pass).
double Loss(const AnfisModel& m, const Dataset& d) {
  double sum = 0.0;
  for (Eigen::Index k = 0; k < d.x.rows(); ++k) {
    const double e = m.Evaluate({d.x(k, 0), d.x(k, 1)}) - d.y(k);
    sum += e * e;
  }
  return 0.5 * sum;
}

AnfisModel Initial(const Dataset& d, MembershipKind kind, size_t mfs = 3) {
  GridOptions options;
  options.mfs_per_input = {mfs};
  options.mf_kind = kind;
  return InitGrid(d, options);
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(PremiseTest, AnalyticAndAutodiffGradientsMatchFiniteDifferenceOfTheLoss) {
  Random rng(21);
  const Dataset data = Wave(200, 0.05, &rng);
  for (MembershipKind kind : {MembershipKind::kGaussian, MembershipKind::kGeneralizedBell}) {
    AnfisModel m = Initial(data, kind);
    // Move off the symmetric initial point so no derivative is 0 by symmetry.
    std::vector<double> theta = GetPremiseParameters(m);
    for (size_t p = 0; p < theta.size(); ++p) theta[p] += 0.03 * rng.Uniform(-1.0, 1.0);
    SetPremiseParameters(theta, &m);
    ASSERT_EQ(theta.size(), kind == MembershipKind::kGaussian ? 12u : 18u);
    for (PremiseJacobian method : {PremiseJacobian::kAnalytic, PremiseJacobian::kAutodiff}) {
      double loss = 0.0;
      const std::vector<double> g = PremiseLossGradient(m, data, 2, 64, &loss, method);
      EXPECT_NEAR(loss, Loss(m, data), 1e-12 * loss);
      for (size_t p = 0; p < theta.size(); ++p) {
        const double h = 1e-6;
        AnfisModel plus = m;
        AnfisModel minus = m;
        std::vector<double> t = theta;
        t[p] += h;
        SetPremiseParameters(t, &plus);
        t[p] -= 2 * h;
        SetPremiseParameters(t, &minus);
        const double fd = (Loss(plus, data) - Loss(minus, data)) / (2 * h);
        EXPECT_NEAR(g[p], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << p;
      }
    }
  }
}

TEST(PremiseTest, AnalyticJacobianMatchesAutodiff) {
  Random rng(28);
  const Dataset data = Wave(150, 0.05, &rng);
  for (MembershipKind kind : {MembershipKind::kGaussian, MembershipKind::kGeneralizedBell}) {
    AnfisModel m = Initial(data, kind);
    std::vector<double> theta = GetPremiseParameters(m);
    for (size_t p = 0; p < theta.size(); ++p) theta[p] += 0.03 * rng.Uniform(-1.0, 1.0);
    SetPremiseParameters(theta, &m);
    Eigen::VectorXd ra, rd;
    RowMatrix ja, jd;
    EvaluatePremiseJacobian(m, data, PremiseJacobian::kAnalytic, 2, 64, &ra, &ja);
    EvaluatePremiseJacobian(m, data, PremiseJacobian::kAutodiff, 2, 64, &rd, &jd);
    ASSERT_EQ(ja.cols(), static_cast<Eigen::Index>(theta.size()));
    EXPECT_LE((ra - rd).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((ja - jd).cwiseAbs().maxCoeff(), 1e-12 * jd.cwiseAbs().maxCoeff());
  }
}

TEST(PremiseTest, AnalyticAndAutodiffTrainingGiveTheSameModel) {
  Random rng(29);
  const Dataset train = Wave(400, 0.05, &rng);
  const Dataset check = Wave(200, 0.05, &rng);
  for (MembershipKind kind : {MembershipKind::kGaussian, MembershipKind::kGeneralizedBell}) {
    std::vector<AnfisModel> models;
    for (PremiseJacobian method : {PremiseJacobian::kAnalytic, PremiseJacobian::kAutodiff}) {
      AnfisModel m = Initial(train, kind);
      TrainOptions options;
      options.premise_jacobian = method;
      options.max_iterations = 4;
      options.patience = 5;
      TrainHybrid(train, &check, options, &m);
      models.push_back(m);
    }
    for (size_t k = 0; k < models[0].mf_params().size(); ++k) {
      const double a = models[0].mf_params()[k], d = models[1].mf_params()[k];
      EXPECT_NEAR(a, d, 1e-9 * std::max(1.0, std::abs(d))) << "mf param " << k;
    }
    for (size_t k = 0; k < models[0].consequents().size(); ++k) {
      const double a = models[0].consequents()[k], d = models[1].consequents()[k];
      EXPECT_NEAR(a, d, 1e-9 * std::max(1.0, std::abs(d))) << "consequent " << k;
    }
  }
}

TEST(PremiseTest, CeresAndJangStepsLowerTheLossWithinBounds) {
  Random rng(22);
  const Dataset data = Wave(300, 0.0, &rng);
  for (MembershipKind kind : {MembershipKind::kGaussian, MembershipKind::kGeneralizedBell}) {
    TrainOptions options;
    options.min_width = 0.05;
    AnfisModel m = Initial(data, kind);
    const double before = Loss(m, data);
    const PremiseStepSummary s = CeresPremiseStep(data, options, &m);
    ASSERT_TRUE(s.success) << s.message;
    EXPECT_TRUE(s.changed);
    EXPECT_NEAR(s.initial_loss, before, 1e-12 * before);
    const double after = Loss(m, data);
    EXPECT_LT(after, 0.9 * before);
    EXPECT_NEAR(s.final_loss, after, 1e-9 * before);
    const std::vector<double> theta = GetPremiseParameters(m);
    const std::vector<double> lower = PremiseLowerBounds(m, 0.05, options.min_bell_shape);
    for (size_t p = 0; p < theta.size(); ++p) EXPECT_GE(theta[p], lower[p]);

    AnfisModel j = Initial(data, kind);
    // A step short enough for the first-order decrease to dominate.
    const PremiseStepSummary js = JangPremiseStep(data, 1e-4, options, &j);
    ASSERT_TRUE(js.success) << js.message;
    EXPECT_LT(Loss(j, data), before);
    // Normalised step: the premise vector moved by exactly the step length.
    const std::vector<double> t0 = GetPremiseParameters(Initial(data, kind));
    const std::vector<double> t1 = GetPremiseParameters(j);
    double moved2 = 0.0;
    for (size_t p = 0; p < t0.size(); ++p) moved2 += (t1[p] - t0[p]) * (t1[p] - t0[p]);
    EXPECT_NEAR(std::sqrt(moved2), 1e-4, 1e-15);
  }
}

// Hybrid learning moves the premise MFs but never those of an input outside the premises: the
// trained model stays exactly affine in it.
TEST(HybridTest, AnInputOutsideThePremisesKeepsItsSharedMf) {
  Random rng(31);
  Dataset d;
  d.input_names = {"h_cm", "u_pct"};
  d.output_name = "y";
  d.x.resize(300, 2);
  d.y.resize(300);
  for (Eigen::Index k = 0; k < d.x.rows(); ++k) {
    d.x(k, 0) = rng.Uniform(0.0, 10.0);
    d.x(k, 1) = rng.Uniform(0.0, 100.0);
    d.y(k) = std::tanh(d.x(k, 0) - 5.0) + 0.02 * d.x(k, 1) + 0.01 * rng.Normal();
  }
  GridOptions grid;
  grid.mfs_per_input = {3};
  grid.in_premise = {true, false};
  AnfisModel m = InitGrid(d, grid);
  const MembershipFunction shared = m.mf(1, 0);
  const std::vector<double> before = GetPremiseParameters(m);
  TrainOptions options;
  options.max_iterations = 5;
  const TrainSummary s = TrainHybrid(d, nullptr, options, &m);
  EXPECT_EQ(s.num_premise_parameters, 6u);  // input 0's three centres and widths
  EXPECT_NE(GetPremiseParameters(m), before);
  EXPECT_EQ(m.mf(1, 0).centre, shared.centre);
  EXPECT_EQ(m.mf(1, 0).width, shared.width);
  ASSERT_TRUE(m.IsValid(nullptr));
  for (double h : {1.0, 5.0, 9.0}) {
    EXPECT_NEAR(m.Evaluate({h, 80.0}) - m.Evaluate({h, 40.0}),
                m.Evaluate({h, 40.0}) - m.Evaluate({h, 0.0}), 1e-10);
  }
}

TEST(HybridTest, ReturnsTheModelWithTheLowestCheckingError) {
  Random rng(23);
  // Few noisy samples and 9 rules: the checking error eventually rises (over-fitting).
  const Dataset train = Wave(80, 0.2, &rng);
  const Dataset check = Wave(400, 0.0, &rng);
  AnfisModel m = Initial(train, MembershipKind::kGaussian);
  // Narrow MFs: a poor start that the first premise steps repair.
  std::vector<double> theta = GetPremiseParameters(m);
  for (size_t p = 1; p < theta.size(); p += 2) theta[p] *= 0.4;
  SetPremiseParameters(theta, &m);
  FitConsequents(train, LeastSquaresOptions{}, &m);
  TrainOptions options;
  options.max_iterations = 25;
  options.patience = 25;
  int calls = 0;
  options.progress = [&](const IterationInfo& info) {
    EXPECT_EQ(info.iteration, calls);
    ++calls;
  };
  const TrainSummary s = TrainHybrid(train, &check, options, &m);
  ASSERT_FALSE(s.iterations.empty());
  EXPECT_EQ(calls, static_cast<int>(s.iterations.size()));
  const std::vector<double> curve = s.CheckCurve();
  const size_t argmin =
      static_cast<size_t>(std::min_element(curve.begin(), curve.end()) - curve.begin());
  EXPECT_EQ(s.best_iteration, s.iterations[argmin].iteration);
  EXPECT_TRUE(s.iterations[argmin].is_best);
  EXPECT_EQ(ComputeRmse(m, check, 2, options.block_rows), s.best_check_rmse);
  EXPECT_EQ(ComputeRmse(m, train, 2, options.block_rows), s.best_train_rmse);
  EXPECT_LT(s.best_check_rmse, curve.front());  // training helped ...
  EXPECT_GT(curve.back(), s.best_check_rmse);   // ... then over-fitted: the last is not the best
  // Training error of the hybrid loop does not increase for LM + LS on the training set.
  EXPECT_LE(s.TrainCurve().back(), s.TrainCurve().front());
  EXPECT_EQ(s.num_rules, 9u);
  EXPECT_EQ(s.num_premise_parameters, 12u);
  EXPECT_EQ(s.num_consequent_parameters, 27u);
  EXPECT_NE(s.BriefReport().find("9 rules"), std::string::npos) << s.BriefReport();
}

TEST(HybridTest, StopsAfterPatienceIterationsWithoutImprovement) {
  Random rng(24);
  const Dataset train = Wave(80, 0.2, &rng);
  const Dataset check = Wave(200, 0.0, &rng);
  AnfisModel m = Initial(train, MembershipKind::kGaussian);
  TrainOptions options;
  options.max_iterations = 200;
  options.patience = 3;
  const TrainSummary s = TrainHybrid(train, &check, options, &m);
  if (s.termination == TerminationReason::kNoImprovement) {
    EXPECT_EQ(s.iterations.back().iteration, s.best_iteration + 3);
  } else {
    EXPECT_EQ(s.termination, TerminationReason::kConverged) << s.message;
  }
}

TEST(HybridTest, DivergingStepsKeepTheBestModel) {
  Random rng(25);
  const Dataset train = Wave(300, 0.0, &rng);
  AnfisModel m = Initial(train, MembershipKind::kGaussian);
  TrainOptions options;
  options.optimizer = PremiseOptimizer::kJang;
  options.jang_initial_step = 3.0;  // z units: throws every MF far off the data
  options.divergence_factor = 1.5;
  options.max_iterations = 20;
  const TrainSummary s = TrainHybrid(train, nullptr, options, &m);
  EXPECT_EQ(s.termination, TerminationReason::kDiverged) << s.BriefReport();
  EXPECT_FALSE(s.message.empty());
  const std::vector<double> curve = s.TrainCurve();
  const size_t argmin =
      static_cast<size_t>(std::min_element(curve.begin(), curve.end()) - curve.begin());
  EXPECT_EQ(s.best_iteration, s.iterations[argmin].iteration);
  EXPECT_EQ(ComputeRmse(m, train, 1, options.block_rows), s.best_train_rmse);
  EXPECT_GT(s.TrainCurve().back(), 1.5 * s.best_train_rmse);
  std::string error;
  EXPECT_TRUE(m.IsValid(&error)) << error;
}

TEST(HybridTest, BitIdenticalAcrossRunsAndThreadCounts) {
  Random rng(26);
  const Dataset train = Wave(700, 0.05, &rng);
  const Dataset check = Wave(300, 0.05, &rng);
  const std::pair<PremiseOptimizer, PremiseJacobian> kSetups[] = {
      {PremiseOptimizer::kCeres, PremiseJacobian::kAnalytic},
      {PremiseOptimizer::kJang, PremiseJacobian::kAnalytic},
      {PremiseOptimizer::kCeres, PremiseJacobian::kAutodiff}};
  for (const auto& [optimizer, method] : kSetups) {
    std::vector<AnfisModel> models;
    for (int threads : {2, 2, 1}) {
      AnfisModel m = Initial(train, MembershipKind::kGeneralizedBell);
      TrainOptions options;
      options.optimizer = optimizer;
      options.premise_jacobian = method;
      options.max_iterations = 6;
      options.num_threads = threads;
      options.block_rows = 64;  // 11 blocks: real parallel work and reductions
      options.least_squares.method = LeastSquaresMethod::kNormalEquations;
      TrainHybrid(train, &check, options, &m);
      models.push_back(m);
    }
    for (size_t k = 1; k < models.size(); ++k) {
      EXPECT_TRUE(SameBits(models[0].mf_params(), models[k].mf_params())) << k;
      EXPECT_TRUE(SameBits(models[0].consequents(), models[k].consequents())) << k;
    }
  }
}

template <typename F>
void ExpectErrorContaining(F f, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no error (expected one containing '" << word << "')";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(HybridTest, BadInputIsAClearErrorBeforeTraining) {
  Random rng(27);
  const Dataset train = Wave(300, 0.0, &rng);
  const AnfisModel initial = Initial(train, MembershipKind::kGaussian);
  TrainOptions options;
  // 9 rules x 3 consequents + 12 premise parameters = 39 > 30 samples.
  Dataset few = train;
  few.x.conservativeResize(30, 2);
  few.y.conservativeResize(30);
  AnfisModel m = initial;
  ExpectErrorContaining([&] { TrainHybrid(few, nullptr, options, &m); }, "39 parameters");
  Dataset flat = train;
  flat.x.col(0).setConstant(1.0);
  ExpectErrorContaining([&] { TrainHybrid(flat, nullptr, options, &m); }, "'x1' is constant");
  Dataset nan_check = train;
  nan_check.y(4) = std::nan("");
  ExpectErrorContaining([&] { TrainHybrid(train, &nan_check, options, &m); }, "row 5");
  TrainOptions bad;
  bad.patience = 0;
  ExpectErrorContaining([&] { TrainHybrid(train, nullptr, bad, &m); }, "patience");
  // The model is untouched by every rejected call.
  EXPECT_TRUE(SameBits(m.mf_params(), initial.mf_params()));
  EXPECT_TRUE(SameBits(m.consequents(), initial.consequents()));
}

}  // namespace
}  // namespace anfis::trainer
