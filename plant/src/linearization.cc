// Eqs. (2)-(4): the tangent linear model of eq. (1) about an operating point.
#include <cmath>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/control_design.h"

namespace anfis::plant {

namespace {

// d/d(dh) of beta a sgn(dh) sqrt(2 g |dh|) = beta a sqrt(2 g) / (2 sqrt|dh|), in cm^2/s.
double OrificeSlope(double beta_times_area, double gravity, double head_cm) {
  return beta_times_area * std::sqrt(2.0 * gravity) / (2.0 * std::sqrt(std::fabs(head_cm)));
}

void RequireHead(double head_cm, const char* name, const OperatingPoint& op) {
  if (std::isfinite(head_cm) && std::fabs(head_cm) >= kMinLinearizationHeadCm) return;
  const auto g = [](double v) { return FormatSignificant(v, 10); };
  throw Error("linearize", std::string(name) + " = " + g(head_cm) + " cm at levels (" + g(op.h[0]) +
                               ", " + g(op.h[1]) + ", " + g(op.h[2]) +
                               ") cm: the square root of eq. (1) is not differentiable at equal "
                               "levels (|head| must be >= " +
                               g(kMinLinearizationHeadCm) + " cm)");
}

}  // namespace

LinearModel Linearize(const PlantParameters& p, const OperatingPoint& op) {
  std::string error;
  if (!p.IsValid(&error)) throw Error("linearize", "plant parameters: " + error);
  if (!std::isfinite(op.u1_pct) || !std::isfinite(op.u2_pct)) {
    throw Error("linearize", "operating point valve commands must be finite");
  }
  const double d12 = op.h[0] - op.h[1];
  const double d23 = op.h[1] - op.h[2];
  const double h3 = op.h[2];
  RequireHead(d12, "H1 - H2", op);
  RequireHead(d23, "H2 - H3", op);
  if (!(h3 >= kMinLinearizationHeadCm)) RequireHead(0.0, "H3", op);
  if (!(op.h[0] > 0 && op.h[1] > 0)) {
    // Levels below 0 count as 0 in eq. (1)'s heads: not differentiable there either.
    throw Error("linearize", "levels must be > 0 cm at the operating point");
  }

  const double g = p.gravity_cm_s2;
  const auto& area = p.tank_area_cm2;
  const double s12 = OrificeSlope(p.beta12 * p.a12_cm2, g, d12);
  const double s23 = OrificeSlope(p.beta23 * p.a23_cm2, g, d23);
  const double s3 = OrificeSlope(p.beta3 * p.a3_cm2, g, h3);

  LinearModel m;
  m.op = op;
  // T = A / slope equals eq. (4)'s A / (beta a) sqrt(2 |dh| / g).
  m.T12 = area[0] / s12;
  m.T12p = area[1] / s12;
  m.T23 = area[1] / s23;
  m.T23p = area[2] / s23;
  m.T3 = area[2] / s3;

  m.A << -1 / m.T12, 1 / m.T12, 0,                       //
      1 / m.T12p, -(1 / m.T12p + 1 / m.T23), 1 / m.T23,  //
      0, 1 / m.T23p, -(1 / m.T23p + 1 / m.T3);
  m.B.setZero();
  m.B(0, 0) = p.k1_cm3_per_pct_s / area[0];
  m.B(2, 1) = p.k2_cm3_per_pct_s / area[2];
  m.C.setIdentity();

  // The affine column from the model itself, so that A X0 + B U0 = f(X0, U0) holds to rounding
  // whatever eq. (1) contains.
  PlantInput in;
  in.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * op.u1_pct;
  in.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * op.u2_pct;
  const Levels f0 = LevelRates(p, op.h, in);
  const Eigen::Vector3d x0(op.h[0], op.h[1], op.h[2]);
  const Eigen::Vector3d rate0(f0[0], f0[1], f0[2]);
  m.B.col(2) = rate0 - m.A * x0 - m.B.col(0) * op.u1_pct - m.B.col(1) * op.u2_pct;
  return m;
}

}  // namespace anfis::plant
