#include "anfis/plant/three_tank_model.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::plant {

double OrificeFlow(double beta_times_area, double gravity, double head_cm) {
  const double s = std::sqrt(2.0 * gravity * std::fabs(head_cm));
  return head_cm >= 0 ? beta_times_area * s : -beta_times_area * s;
}

TankFlows ComputeFlows(const PlantParameters& p, const Levels& h, const PlantInput& in) {
  const double g = p.gravity_cm_s2;
  Levels head;
  for (int i = 0; i < 3; ++i) head[i] = h[i] > 0 ? h[i] : 0.0;
  TankFlows f;
  f.q12 = OrificeFlow(p.beta12 * p.a12_cm2, g, head[0] - head[1]);
  f.q23 = OrificeFlow(p.beta23 * p.a23_cm2, g, head[1] - head[2]);
  f.q3 = OrificeFlow(p.beta3 * p.a3_cm2, g, head[2]);
  for (int i = 0; i < 3; ++i) {
    f.drain[i] =
        in.drain_open[i] ? OrificeFlow(p.drain_ratio[i] * p.drain_area_cm2[i], g, head[i]) : 0.0;
    f.inflow[i] = in.extra_inflow_cm3_s[i];
  }
  f.inflow[0] += in.cv1_flow_cm3_s;
  f.inflow[2] += in.cv2_flow_cm3_s;
  return f;
}

Levels LevelRates(const PlantParameters& p, const TankFlows& f) {
  const auto& A = p.tank_area_cm2;
  return {(f.inflow[0] - f.q12 - f.drain[0]) / A[0],
          (f.inflow[1] + f.q12 - f.q23 - f.drain[1]) / A[1],
          (f.inflow[2] + f.q23 - f.q3 - f.drain[2]) / A[2]};
}

Levels LevelRates(const PlantParameters& p, const Levels& h, const PlantInput& in) {
  return LevelRates(p, ComputeFlows(p, h, in));
}

namespace {

// Newton on F(z) = 0 with z = (s12, s23, w): s12 = sgn(h1-h2) sqrt|h1-h2| and likewise s23, so
// that the interaction flows are linear in the unknowns and the square root's infinite slope at
// equal levels (the reconfigured plant, where tanks 1 and 2 settle at h3) does not stall Newton.
// w is h3, u1 or u2 depending on the problem. The residual is eq. (1)'s rates scaled to flows
// (cm^3/s); its Jacobian is taken by central differences on this 3x3 smooth system.
template <typename Residual>
Eigen::Vector3d SolveNewton(Residual residual, Eigen::Vector3d z, const char* what) {
  for (int iter = 0; iter < 200; ++iter) {
    const Eigen::Vector3d r = residual(z);
    if (r.cwiseAbs().maxCoeff() < 1e-11) return z;
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
      const double step = 1e-6 * std::max(1.0, std::fabs(z[k]));
      Eigen::Vector3d zp = z, zm = z;
      zp[k] += step;
      zm[k] -= step;
      J.col(k) = (residual(zp) - residual(zm)) / (2 * step);
    }
    const Eigen::Vector3d dz = J.colPivHouseholderQr().solve(-r);
    if (!dz.allFinite()) break;
    // Damping: halve the step until the residual decreases.
    double lambda = 1.0;
    const double r0 = r.norm();
    for (int k = 0; k < 40; ++k) {
      if (residual(z + lambda * dz).norm() < r0) break;
      lambda *= 0.5;
    }
    z += lambda * dz;
  }
  throw Error("steady state", std::string("Newton did not converge (") + what + ")");
}

double SignedSquare(double s) { return s * std::fabs(s); }

// Levels from (s12, s23, h3).
Levels LevelsFrom(double s12, double s23, double h3) {
  const double h2 = h3 + SignedSquare(s23);
  return {h2 + SignedSquare(s12), h2, h3};
}

void CheckInside(const PlantParameters& p, const OperatingPoint& op) {
  for (int i = 0; i < 3; ++i) {
    if (!(op.h[i] >= 0 && op.h[i] <= p.tank_height_cm)) {
      throw Error("steady state", "level h" + std::to_string(i + 1) + " = " +
                                      FormatFixedPrintf(op.h[i], 6) +
                                      " cm is outside the tank [0, " +
                                      FormatFixedPrintf(p.tank_height_cm, 6) + "] cm");
    }
  }
}

Eigen::Vector3d Rates(const PlantParameters& p, const Levels& h, const PlantInput& in) {
  const Levels r = LevelRates(p, h, in);
  return {r[0] * p.tank_area_cm2[0], r[1] * p.tank_area_cm2[1], r[2] * p.tank_area_cm2[2]};
}

// The drain-free chain in closed form, as (s12, s23, h3): Newton's starting point.
Eigen::Vector3d ChainGuess(const PlantParameters& p, double q1, double q3_in) {
  const double g2 = 2 * p.gravity_cm_s2;
  const double h3 = std::pow(std::max(q1 + q3_in, 0.0) / (p.beta3 * p.a3_cm2), 2) / g2;
  const double s23 = q1 / (p.beta23 * p.a23_cm2) / std::sqrt(g2);
  const double s12 = q1 / (p.beta12 * p.a12_cm2) / std::sqrt(g2);
  return {s12, s23, h3};
}

}  // namespace

OperatingPoint SolveSteadyState(const PlantParameters& p, double u1_pct, double u2_pct,
                                const PlantInput& extra) {
  PlantInput in = extra;
  in.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * u1_pct;
  in.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * u2_pct;
  const Eigen::Vector3d z = SolveNewton(
      [&](const Eigen::Vector3d& v) { return Rates(p, LevelsFrom(v[0], v[1], v[2]), in); },
      ChainGuess(p, in.cv1_flow_cm3_s + in.extra_inflow_cm3_s[0],
                 in.cv2_flow_cm3_s + in.extra_inflow_cm3_s[2]),
      "fixed valve commands");
  OperatingPoint op{LevelsFrom(z[0], z[1], z[2]), u1_pct, u2_pct};
  CheckInside(p, op);
  return op;
}

OperatingPoint SolveOperatingPointForH3(const PlantParameters& p, double h3_cm, double u2_pct,
                                        const PlantInput& extra) {
  PlantInput in = extra;
  in.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * u2_pct;
  const double q3 = OrificeFlow(p.beta3 * p.a3_cm2, p.gravity_cm_s2, h3_cm);
  const double q1 = std::max(q3 - in.cv2_flow_cm3_s, 0.0);
  Eigen::Vector3d guess = ChainGuess(p, q1, in.cv2_flow_cm3_s);
  guess[2] = q1 / p.k1_cm3_per_pct_s;
  const Eigen::Vector3d z = SolveNewton(
      [&](const Eigen::Vector3d& v) {
        PlantInput i = in;
        i.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * v[2];
        return Rates(p, LevelsFrom(v[0], v[1], h3_cm), i);
      },
      guess, "h3 set point with u2 fixed");
  OperatingPoint op{LevelsFrom(z[0], z[1], h3_cm), z[2], u2_pct};
  if (!(op.u1_pct >= 0 && op.u1_pct <= 100)) {
    throw Error("steady state", "h3 = " + FormatFixedPrintf(h3_cm, 6) + " cm needs u1 = " +
                                    FormatFixedPrintf(op.u1_pct, 6) + " %, outside [0, 100] %");
  }
  CheckInside(p, op);
  return op;
}

OperatingPoint SolveOperatingPointForH3WithU2(const PlantParameters& p, double h3_cm, double u1_pct,
                                              const PlantInput& extra) {
  PlantInput in = extra;
  in.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * u1_pct;
  const double q3 = OrificeFlow(p.beta3 * p.a3_cm2, p.gravity_cm_s2, h3_cm);
  const double q1 = in.cv1_flow_cm3_s + in.extra_inflow_cm3_s[0];
  const double q3_in = std::max(q3 - q1, 0.0);
  Eigen::Vector3d guess = ChainGuess(p, q1, q3_in);
  guess[2] = q3_in / p.k2_cm3_per_pct_s;
  const Eigen::Vector3d z = SolveNewton(
      [&](const Eigen::Vector3d& v) {
        PlantInput i = in;
        i.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * v[2];
        return Rates(p, LevelsFrom(v[0], v[1], h3_cm), i);
      },
      guess, "h3 set point with u1 fixed");
  OperatingPoint op{LevelsFrom(z[0], z[1], h3_cm), u1_pct, z[2]};
  if (!(op.u2_pct >= 0 && op.u2_pct <= 100)) {
    throw Error("steady state", "h3 = " + FormatFixedPrintf(h3_cm, 6) + " cm needs u2 = " +
                                    FormatFixedPrintf(op.u2_pct, 6) + " %, outside [0, 100] %");
  }
  CheckInside(p, op);
  return op;
}

}  // namespace anfis::plant
