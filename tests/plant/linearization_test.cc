// Eqs. (2)-(4): the analytic Jacobian against central differences of eq. (1), the time constants
// against eq. (4)'s formulas, and the affine column against the corrected eq. (4) third column.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/plant/control_design.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::plant {
namespace {

PlantParameters Default() { return LoadPlantParameters(kDefaultPlantFile); }

Eigen::Vector3d Rates(const PlantParameters& p, const Eigen::Vector3d& h, double u1, double u2) {
  PlantInput in;
  in.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * u1;
  in.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * u2;
  const Levels r = LevelRates(p, {h[0], h[1], h[2]}, in);
  return {r[0], r[1], r[2]};
}

// Central differences of eq. (1) in the levels and valve commands.
void FiniteDifferenceJacobian(const PlantParameters& p, const OperatingPoint& op,
                              Eigen::Matrix3d* a, Eigen::Vector3d* b1, Eigen::Vector3d* b2) {
  const Eigen::Vector3d h(op.h[0], op.h[1], op.h[2]);
  const double eps = 1e-5;  // cm; heads here are >= 0.5 cm
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d hp = h, hm = h;
    hp[k] += eps;
    hm[k] -= eps;
    a->col(k) =
        (Rates(p, hp, op.u1_pct, op.u2_pct) - Rates(p, hm, op.u1_pct, op.u2_pct)) / (2 * eps);
  }
  const double du = 1e-3;  // %
  *b1 =
      (Rates(p, h, op.u1_pct + du, op.u2_pct) - Rates(p, h, op.u1_pct - du, op.u2_pct)) / (2 * du);
  *b2 =
      (Rates(p, h, op.u1_pct, op.u2_pct + du) - Rates(p, h, op.u1_pct, op.u2_pct - du)) / (2 * du);
}

std::vector<OperatingPoint> TestPoints(const PlantParameters& p) {
  return {
      SolveOperatingPointForH3(p, 20.0, 10.0),  // the paper's results scenario
      SolveSteadyState(p, 80.0, 0.0),           // Table 2's levels
      {{10.0, 25.0, 15.0}, 30.0, 50.0},         // h2 > h1: flow 2 -> 1 (not a steady state)
      {{40.0, 12.0, 30.0}, 5.0, 90.0},          // h3 > h2: flow 3 -> 2
      {{5.0, 20.0, 35.0}, 0.0, 100.0},          // both pipes reversed
      {{59.0, 58.5, 0.6}, 100.0, 0.0},          // small heads: steep square-root slope
  };
}

TEST(Linearize, JacobianMatchesCentralDifferences) {
  const PlantParameters p = Default();
  for (const OperatingPoint& op : TestPoints(p)) {
    SCOPED_TRACE("levels " + std::to_string(op.h[0]) + ", " + std::to_string(op.h[1]) + ", " +
                 std::to_string(op.h[2]));
    const LinearModel m = Linearize(p, op);
    Eigen::Matrix3d a;
    Eigen::Vector3d b1, b2;
    FiniteDifferenceJacobian(p, op, &a, &b1, &b2);
    const double scale = m.A.cwiseAbs().maxCoeff();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(m.A(i, j), a(i, j), 1e-6 * scale) << i << "," << j;
      EXPECT_NEAR(m.B(i, 0), b1[i], 1e-9);
      EXPECT_NEAR(m.B(i, 1), b2[i], 1e-9);
    }
    EXPECT_TRUE(m.C.isIdentity());
  }
}

TEST(Linearize, TimeConstantsAreEq4) {
  const PlantParameters p = Default();
  const double g = p.gravity_cm_s2;
  for (const OperatingPoint& op : TestPoints(p)) {
    const LinearModel m = Linearize(p, op);
    const double d12 = std::fabs(op.h[0] - op.h[1]);
    const double d23 = std::fabs(op.h[1] - op.h[2]);
    const auto& area = p.tank_area_cm2;
    EXPECT_NEAR(m.T12, area[0] / (p.beta12 * p.a12_cm2) * std::sqrt(2 * d12 / g), 1e-9 * m.T12);
    EXPECT_NEAR(m.T12p, area[1] / (p.beta12 * p.a12_cm2) * std::sqrt(2 * d12 / g), 1e-9 * m.T12p);
    EXPECT_NEAR(m.T23, area[1] / (p.beta23 * p.a23_cm2) * std::sqrt(2 * d23 / g), 1e-9 * m.T23);
    EXPECT_NEAR(m.T23p, area[2] / (p.beta23 * p.a23_cm2) * std::sqrt(2 * d23 / g), 1e-9 * m.T23p);
    EXPECT_NEAR(m.T3, area[2] / (p.beta3 * p.a3_cm2) * std::sqrt(2 * op.h[2] / g), 1e-9 * m.T3);
    EXPECT_DOUBLE_EQ(m.B(0, 0), p.k1_cm3_per_pct_s / area[0]);
    EXPECT_DOUBLE_EQ(m.B(2, 1), p.k2_cm3_per_pct_s / area[2]);
  }
}

// The Taylor expansion of sgn(d) sqrt|d| about d0 has the constant term sgn(d0) sqrt|d0| / 2,
// which with eq. (4)'s T's is the head d0 itself over T: (1/T12)(H1 - H2), not sqrt(H1 - H2).
TEST(Linearize, AffineColumnIsCorrectedEq4AndExactAtOperatingPoint) {
  const PlantParameters p = Default();
  for (const OperatingPoint& op : TestPoints(p)) {
    const LinearModel m = Linearize(p, op);
    const double d12 = op.h[0] - op.h[1], d23 = op.h[1] - op.h[2], h3 = op.h[2];
    EXPECT_NEAR(m.B(0, 2), -d12 / m.T12, 1e-12);
    EXPECT_NEAR(m.B(1, 2), d12 / m.T12p - d23 / m.T23, 1e-12);
    EXPECT_NEAR(m.B(2, 2), d23 / m.T23p - h3 / m.T3, 1e-12);

    const Eigen::Vector3d x0(op.h[0], op.h[1], op.h[2]);
    const Eigen::Vector3d u0(op.u1_pct, op.u2_pct, 1.0);
    const Eigen::Vector3d f0 = Rates(p, x0, op.u1_pct, op.u2_pct);
    EXPECT_LT((m.A * x0 + m.B * u0 - f0).cwiseAbs().maxCoeff(), 1e-15);
  }
}

// First-order accuracy: the linear model's error on a perturbation shrinks quadratically.
TEST(Linearize, ErrorIsSecondOrderInThePerturbation) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveOperatingPointForH3(p, 20.0, 10.0);
  const LinearModel m = Linearize(p, op);
  const Eigen::Vector3d x0(op.h[0], op.h[1], op.h[2]);
  const Eigen::Vector3d dir(0.3, -0.2, 0.1);
  auto err = [&](double s) {
    const Eigen::Vector3d x = x0 + s * dir;
    const double u1 = op.u1_pct + 2 * s, u2 = op.u2_pct - s;
    return (m.A * x + m.B * Eigen::Vector3d(u1, u2, 1.0) - Rates(p, x, u1, u2)).norm();
  };
  const double e1 = err(0.1), e2 = err(0.05);
  EXPECT_GT(e1, 0);
  EXPECT_NEAR(e1 / e2, 4.0, 0.2);
}

TEST(Linearize, EqualLevelsOrEmptyTankThrow) {
  const PlantParameters p = Default();
  const OperatingPoint cases[] = {
      {{20.0, 20.0, 15.0}, 10.0, 10.0},  // h1 = h2
      {{25.0, 20.0, 20.0}, 10.0, 10.0},  // h2 = h3
      {{25.0, 20.0, 0.0}, 10.0, 10.0},   // empty tank 3
      {{25.0, std::nan(""), 10.0}, 10.0, 10.0},
  };
  for (const OperatingPoint& op : cases) EXPECT_THROW(Linearize(p, op), Error);
  // The reconfigured steady state (u1 = 0): all levels equal.
  EXPECT_THROW(Linearize(p, SolveOperatingPointForH3WithU2(p, 20.0, 0.0)), Error);
}

}  // namespace
}  // namespace anfis::plant
