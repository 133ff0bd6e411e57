// Initial structures (trainer/initialization.h): genfis1-style grid (centres, widths, crossing
// at 0.5 checked by evaluating the MFs), subtractive clustering on well-separated clusters, and
// the errors for constant columns and NaN.
#include "anfis/trainer/initialization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"
#include "anfis/runtime/membership.h"
#include "anfis/trainer/premise.h"

namespace anfis::trainer {
namespace {

using runtime::MembershipKind;

double Membership(const MembershipFunction& mf, double z) {
  const double p[3] = {mf.centre, mf.width, mf.shape};
  double log_mu = 0.0;
  EXPECT_TRUE(runtime::LogMembership(mf.kind, p, z, &log_mu));
  return std::exp(log_mu);
}

Dataset PlaneData(size_t n, Random* rng) {
  Dataset d;
  d.input_names = {"h_cm", "u_pct"};
  d.output_name = "y";
  d.x.resize(static_cast<Eigen::Index>(n), 2);
  d.y.resize(static_cast<Eigen::Index>(n));
  for (Eigen::Index k = 0; k < d.x.rows(); ++k) {
    d.x(k, 0) = rng->Uniform(10.0, 50.0);
    d.x(k, 1) = rng->Uniform(0.0, 100.0);
    d.y(k) = 0.5 * d.x(k, 0) - 0.1 * d.x(k, 1) + 3.0;
  }
  return d;
}

TEST(GridInitTest, CentresSpanTheRangeAndNeighboursCrossAtOneHalf) {
  Random rng(2);
  const Dataset data = PlaneData(400, &rng);
  const DataRange range = ComputeRange(data);
  for (MembershipKind kind : {MembershipKind::kGaussian, MembershipKind::kGeneralizedBell}) {
    GridOptions options;
    options.mfs_per_input = {3, 4};
    options.mf_kind = kind;
    const AnfisModel m = InitGrid(data, options);
    EXPECT_EQ(m.num_rules(), 12u);
    for (size_t i = 0; i < 2; ++i) {
      const Eigen::Index ii = static_cast<Eigen::Index>(i);
      // Scaling is part of the model: z = 0 at the data minimum, 1 at the maximum.
      EXPECT_EQ(m.offset(i), range.min(ii));
      EXPECT_DOUBLE_EQ(m.scale(i), range.max(ii) - range.min(ii));
      const size_t count = options.mfs_per_input[i];
      for (size_t j = 0; j < count; ++j) {
        EXPECT_NEAR(m.mf(i, j).centre, static_cast<double>(j) / static_cast<double>(count - 1),
                    1e-15);
        EXPECT_EQ(m.mf(i, j).kind, kind);
        EXPECT_NEAR(Membership(m.mf(i, j), m.mf(i, j).centre), 1.0, 1e-15);
      }
      for (size_t j = 0; j + 1 < count; ++j) {
        const double mid = 0.5 * (m.mf(i, j).centre + m.mf(i, j + 1).centre);
        EXPECT_NEAR(Membership(m.mf(i, j), mid), 0.5, 1e-12);
        EXPECT_NEAR(Membership(m.mf(i, j + 1), mid), 0.5, 1e-12);
      }
    }
    // The plane is inside the model class: the first least-squares fit reproduces it.
    EXPECT_LT(ComputeRmse(m, data), 1e-9);
  }
}

TEST(GridInitTest, SingleMfCrossesOneHalfAtTheRangeEnds) {
  Random rng(4);
  const Dataset data = PlaneData(50, &rng);
  GridOptions options;
  options.mfs_per_input = {1};
  const AnfisModel m = InitGrid(data, options);
  EXPECT_NEAR(Membership(m.mf(0, 0), 0.0), 0.5, 1e-12);
  EXPECT_NEAR(Membership(m.mf(0, 0), 1.0), 0.5, 1e-12);
}

TEST(GridInitTest, ConstantInputAndNanAreClearErrors) {
  Random rng(6);
  Dataset data = PlaneData(50, &rng);
  data.x.col(1).setConstant(42.0);
  try {
    InitGrid(data, GridOptions{});
    ADD_FAILURE() << "no error for a constant input";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("u_pct"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("constant"), std::string::npos) << e.what();
  }
  data = PlaneData(50, &rng);
  data.x(7, 0) = std::nan("");
  try {
    InitGrid(data, GridOptions{});
    ADD_FAILURE() << "no error for NaN";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("row 8"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("h_cm"), std::string::npos) << e.what();
  }
  GridOptions wrong;
  wrong.mfs_per_input = {2, 2, 2};
  EXPECT_THROW(InitGrid(PlaneData(50, &rng), wrong), Error);
}

// Three tight, well-separated blobs in 2-D (plus a few points between them).
Eigen::MatrixXd Blobs(Random* rng, const double centres[3][2]) {
  Eigen::MatrixXd p(3 * 60, 2);
  for (Eigen::Index c = 0; c < 3; ++c) {
    for (Eigen::Index k = 0; k < 60; ++k) {
      p(c * 60 + k, 0) = centres[c][0] + 0.02 * rng->Normal();
      p(c * 60 + k, 1) = centres[c][1] + 0.02 * rng->Normal();
    }
  }
  return p;
}

TEST(SubclustTest, FindsWellSeparatedClusters) {
  Random rng(9);
  const double truth[3][2] = {{0.0, 0.0}, {1.0, 2.0}, {0.2, 4.0}};
  const Eigen::MatrixXd points = Blobs(&rng, truth);
  SubclustOptions options;
  options.radii = {0.3};
  const SubclustResult result = Subclust(points, options);
  ASSERT_EQ(result.centres.rows(), 3);
  std::vector<bool> found(3, false);
  for (Eigen::Index c = 0; c < 3; ++c) {
    for (int t = 0; t < 3; ++t) {
      if (std::hypot(result.centres(c, 0) - truth[t][0], result.centres(c, 1) - truth[t][1]) <
          0.1) {
        found[static_cast<size_t>(t)] = true;
      }
    }
  }
  EXPECT_TRUE(found[0] && found[1] && found[2]);
  // sigma = r_a (max - min) / sqrt(8) per dimension.
  for (Eigen::Index d = 0; d < 2; ++d) {
    EXPECT_DOUBLE_EQ(result.sigmas(d), 0.3 * (result.max(d) - result.min(d)) / std::sqrt(8.0));
  }
  // Potentials of accepted centres never increase (each is the current maximum).
  EXPECT_GE(result.potentials(0), result.potentials(1));
  EXPECT_GE(result.potentials(1), result.potentials(2));
  // Determinism and thread independence.
  options.num_threads = 1;
  const SubclustResult again = Subclust(points, options);
  EXPECT_EQ(again.centres, result.centres);
}

TEST(SubclustTest, ALargeRadiusMergesTheClusters) {
  Random rng(10);
  const double truth[3][2] = {{0.0, 0.0}, {0.1, 0.1}, {0.2, 0.0}};
  SubclustOptions options;
  options.radii = {1.0};
  EXPECT_EQ(Subclust(Blobs(&rng, truth), options).centres.rows(), 1);
}

TEST(ScatterInitTest, OneRulePerClusterWithSigmaFromTheRadius) {
  Random rng(12);
  Dataset data;
  data.input_names = {"a", "b"};
  data.output_name = "y";
  const double truth[3][2] = {{0.0, 0.0}, {1.0, 2.0}, {0.2, 4.0}};
  data.x = Blobs(&rng, truth);
  data.y = (data.x.col(0) - 2.0 * data.x.col(1)).eval();
  ScatterOptions options;
  options.subclust.radii = {0.3};
  options.cluster_output = false;
  const AnfisModel m = InitScatter(data, options);
  EXPECT_EQ(m.partition(), runtime::Partition::kScatter);
  EXPECT_EQ(m.num_rules(), 3u);
  for (size_t i = 0; i < 2; ++i) {
    for (size_t r = 0; r < 3; ++r) {
      EXPECT_NEAR(m.mf(i, r).width, 0.3 / std::sqrt(8.0), 1e-15);
      EXPECT_GE(m.mf(i, r).centre, 0.0);
      EXPECT_LE(m.mf(i, r).centre, 1.0);
    }
  }
  EXPECT_LT(ComputeRmse(m, data), 1e-9);  // linear target: exact after the first LS fit
  data.x.col(0).setConstant(1.0);
  EXPECT_THROW(InitScatter(data, options), Error);
}

// y nonlinear in h and affine in u with an h-dependent slope: the trained model is exactly affine
// in u, with one shared MF on it, held by the premise step.
TEST(ScatterInitTest, AnInputOutsideThePremisesEntersTheConsequentsOnly) {
  Random rng(5);
  Dataset data = PlaneData(400, &rng);
  for (Eigen::Index k = 0; k < data.x.rows(); ++k) {
    const double h = data.x(k, 0), u = data.x(k, 1);
    data.y(k) = std::sin(h / 8.0) + 0.01 * u * (1.0 + h / 50.0);
  }
  ScatterOptions options;
  options.subclust.radii = {0.4};
  options.in_premise = {true, false};
  const AnfisModel m = InitScatter(data, options);
  ASSERT_TRUE(m.IsValid(nullptr));
  EXPECT_TRUE(m.inputs()[0].premise);
  EXPECT_FALSE(m.inputs()[1].premise);
  ASSERT_GT(m.num_rules(), 1u);
  for (size_t r = 0; r < m.num_rules(); ++r) {
    EXPECT_EQ(m.mf(1, r).centre, OutsidePremiseMf().centre);
    EXPECT_EQ(m.mf(1, r).width, OutsidePremiseMf().width);
  }
  // The premise step has no parameter on u: only input 0's centres and widths.
  EXPECT_EQ(PremiseSlots(m).size(), 2 * m.num_rules());
  for (double h : {12.0, 30.0, 47.0}) {
    const double y0 = m.Evaluate({h, 0.0}), y1 = m.Evaluate({h, 50.0}), y2 = m.Evaluate({h, 100.0});
    EXPECT_NEAR(y2 - y1, y1 - y0, 1e-10) << "h = " << h;
  }
  GridOptions grid;
  grid.mfs_per_input = {3};
  grid.in_premise = {true, false};
  const AnfisModel g = InitGrid(data, grid);
  EXPECT_EQ(g.num_rules(), 3u);
  EXPECT_EQ(g.mf_count(1), 1u);
  EXPECT_FALSE(g.inputs()[1].premise);
  options.in_premise = {false, false};
  EXPECT_THROW(InitScatter(data, options), Error);
  options.in_premise = {true};
  EXPECT_THROW(InitScatter(data, options), Error);
}

}  // namespace
}  // namespace anfis::trainer
