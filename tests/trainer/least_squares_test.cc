// Least squares for the consequents (trainer/least_squares.h): exact recovery on noise-free data
// from a random model, rank-deficient problems, blocked normal equations vs dense QR, threads.
#include "anfis/trainer/least_squares.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"

namespace anfis::trainer {
namespace {

// A grid model with 2 inputs x 2 MFs (4 rules) over x in [0, 10] x [-5, 5], random consequents.
AnfisModel RandomModel(Random* rng) {
  AnfisModel m = AnfisModel::Grid({{"a", "", 0}, {"b", "", 0}}, {2, 2});
  m.set_scaling(0, 0.0, 10.0);
  m.set_scaling(1, -5.0, 10.0);
  for (size_t i = 0; i < 2; ++i) {
    for (size_t j = 0; j < 2; ++j) {
      m.set_mf(i, j,
               MembershipFunction::Gaussian(static_cast<double>(j) + rng->Uniform(-0.1, 0.1),
                                            0.4 + rng->Uniform(0.0, 0.2)));
    }
  }
  for (size_t r = 0; r < m.num_rules(); ++r) {
    m.set_consequent(r, {rng->Uniform(-2, 2), rng->Uniform(-2, 2)}, rng->Uniform(-1, 1));
  }
  return m;
}

// Noise-free samples of `model` at random inputs in its scaled box.
Dataset Sample(const AnfisModel& model, size_t n, Random* rng) {
  Dataset d;
  d.input_names = {"a", "b"};
  d.output_name = "y";
  d.x.resize(static_cast<Eigen::Index>(n), 2);
  d.y.resize(static_cast<Eigen::Index>(n));
  for (Eigen::Index k = 0; k < d.x.rows(); ++k) {
    d.x(k, 0) = rng->Uniform(0.0, 10.0);
    d.x(k, 1) = rng->Uniform(-5.0, 5.0);
    d.y(k) = model.Evaluate({d.x(k, 0), d.x(k, 1)});
  }
  return d;
}

void ExpectConsequentsNear(const AnfisModel& a, const AnfisModel& b, double tol) {
  ASSERT_EQ(a.consequents().size(), b.consequents().size());
  for (size_t k = 0; k < a.consequents().size(); ++k) {
    EXPECT_NEAR(a.consequents()[k], b.consequents()[k], tol) << "consequent " << k;
  }
}

TEST(LeastSquaresTest, RecoversKnownConsequentsWithEveryMethod) {
  Random rng(7);
  const AnfisModel truth = RandomModel(&rng);
  const Dataset data = Sample(truth, 3000, &rng);
  for (LeastSquaresMethod method :
       {LeastSquaresMethod::kDenseQr, LeastSquaresMethod::kNormalEquations}) {
    AnfisModel fit = truth;
    for (size_t r = 0; r < fit.num_rules(); ++r) fit.set_consequent(r, {0.0, 0.0}, 0.0);
    LeastSquaresOptions options;
    options.method = method;
    options.block_rows = 256;  // many blocks, the last one short
    const LeastSquaresSummary s = FitConsequents(data, options, &fit);
    EXPECT_EQ(s.used_dense_qr, method == LeastSquaresMethod::kDenseQr);
    EXPECT_EQ(s.num_parameters, 12u);
    EXPECT_EQ(s.zero_columns, 0u);
    ExpectConsequentsNear(fit, truth, 1e-7);
    EXPECT_LT(s.train_rmse, 1e-10);
  }
}

TEST(LeastSquaresTest, NormalEquationsAreBitIdenticalForAnyThreadCount) {
  Random rng(11);
  const AnfisModel truth = RandomModel(&rng);
  Dataset data = Sample(truth, 5000, &rng);
  for (Eigen::Index k = 0; k < data.y.size(); ++k) data.y(k) += 0.01 * rng.Normal();
  LeastSquaresOptions options;
  options.method = LeastSquaresMethod::kNormalEquations;
  options.block_rows = 100;  // 50 blocks: several waves
  AnfisModel one = truth;
  AnfisModel two = truth;
  options.num_threads = 1;
  FitConsequents(data, options, &one);
  options.num_threads = 2;
  FitConsequents(data, options, &two);
  ASSERT_EQ(one.consequents().size(), two.consequents().size());
  EXPECT_EQ(0, std::memcmp(one.consequents().data(), two.consequents().data(),
                           one.consequents().size() * sizeof(double)));
  EXPECT_EQ(ComputeRmse(one, data, 1, 100), ComputeRmse(one, data, 2, 100));
}

// A rule whose MFs sit far outside the data never fires: its regressor columns are 0.
TEST(LeastSquaresTest, RuleThatNeverFiresSolvesWithZeroConsequent) {
  Random rng(3);
  AnfisModel truth = AnfisModel::Scatter({{"a", "", 0}, {"b", "", 0}}, 3);
  truth.set_scaling(0, 0.0, 10.0);
  truth.set_scaling(1, -5.0, 10.0);
  const double centres[3] = {0.2, 0.8, 1e6};
  for (size_t r = 0; r < 3; ++r) {
    for (size_t i = 0; i < 2; ++i)
      truth.set_mf(i, r, MembershipFunction::Gaussian(centres[r], 0.3));
    truth.set_consequent(r, {1.0 + static_cast<double>(r), -0.5}, 0.25 * static_cast<double>(r));
  }
  const Dataset data = Sample(truth, 400, &rng);
  for (LeastSquaresMethod method :
       {LeastSquaresMethod::kDenseQr, LeastSquaresMethod::kNormalEquations}) {
    AnfisModel fit = truth;
    LeastSquaresOptions options;
    options.method = method;
    const LeastSquaresSummary s = FitConsequents(data, options, &fit);
    EXPECT_EQ(s.zero_columns, 3u);
    for (size_t k = 0; k < 6; ++k) EXPECT_NEAR(fit.consequents()[k], truth.consequents()[k], 1e-7);
    for (size_t k = 6; k < 9; ++k) EXPECT_EQ(fit.consequents()[k], 0.0);
    EXPECT_LT(s.train_rmse, 1e-9);
  }
}

// An input that is constant in the data makes w_r z_i proportional to w_r: dependent columns.
// The fit must still reproduce the data exactly, with finite consequents.
TEST(LeastSquaresTest, ConstantInputColumnIsRankDeficientButSolves) {
  Random rng(5);
  const AnfisModel truth = RandomModel(&rng);
  Dataset data = Sample(truth, 500, &rng);
  for (Eigen::Index k = 0; k < data.x.rows(); ++k) {
    data.x(k, 1) = 1.5;
    data.y(k) = truth.Evaluate({data.x(k, 0), 1.5});
  }
  for (LeastSquaresMethod method :
       {LeastSquaresMethod::kDenseQr, LeastSquaresMethod::kNormalEquations}) {
    AnfisModel fit = truth;
    LeastSquaresOptions options;
    options.method = method;
    const LeastSquaresSummary s = FitConsequents(data, options, &fit);
    // With z_1 fixed, rules (j, 0) and (j, 1) fire in a fixed ratio: the columns span only
    // {wbar_j z_0, wbar_j} for the two MFs j of input 0, rank 4 of 12.
    if (method == LeastSquaresMethod::kDenseQr) {
      EXPECT_EQ(s.rank, 4u);
    }
    for (double c : fit.consequents()) EXPECT_TRUE(std::isfinite(c));
    EXPECT_LT(s.train_rmse, 1e-7);
  }
}

TEST(LeastSquaresTest, CallerFedBlocksRecoverTheConsequents) {
  Random rng(8);
  const AnfisModel truth = RandomModel(&rng);
  const Dataset data = Sample(truth, 1000, &rng);
  AnfisModel fit = truth;
  for (size_t r = 0; r < fit.num_rules(); ++r) fit.set_consequent(r, {0.0, 0.0}, 0.0);
  ConsequentNormalEquations normal(fit);
  for (Eigen::Index begin : {0, 300, 700}) {
    const Eigen::Index rows = begin == 0 ? 300 : (begin == 300 ? 400 : 300);
    normal.AddBlock(data.x.middleRows(begin, rows), data.y.segment(begin, rows));
  }
  EXPECT_EQ(normal.num_samples(), 1000u);
  normal.Solve(1e-12, &fit);
  ExpectConsequentsNear(fit, truth, 1e-7);
  EXPECT_THROW(normal.AddBlock(data.x.leftCols(1), data.y), Error);
}

TEST(LeastSquaresTest, RejectsModelOfWrongSizeAndBadOptions) {
  Random rng(1);
  AnfisModel truth = RandomModel(&rng);
  Dataset data = Sample(truth, 50, &rng);
  AnfisModel one_input = AnfisModel::Grid({{"a", "", 0}}, {2});
  EXPECT_THROW(FitConsequents(data, LeastSquaresOptions{}, &one_input), Error);
  LeastSquaresOptions bad;
  bad.block_rows = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("block_rows"), std::string::npos);
  EXPECT_THROW(FitConsequents(data, bad, &truth), Error);
}

}  // namespace
}  // namespace anfis::trainer
