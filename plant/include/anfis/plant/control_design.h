// Linearisation of eq. (1) (eqs. (2)-(4)) and state-feedback design with integral action by pole
// placement (paper section III, Fig. 3; eq. (24) for the reconfigured loop on u2).
//
// Linear model about an operating point (X0, U0), in absolute variables as the paper writes it:
//   dX/dt = A X + B U,  U = [u1 u2 1]^T,  Y = C X
// The third column of B is the affine term that makes the model exact at the operating point:
// B(:,3) = f(X0, U0) - A X0 - B(:,1:2) U0. (The paper's eq. (4) prints it with sqrt(H1-H2) where
// dimensional analysis and the Taylor expansion give (H1-H2); see README.)
//
// Gains: the augmented system [x; xi], xi' = r - x3, with u = -K x + K_I xi, is given the
// requested closed-loop poles (continuous-time, 1/s) either in continuous time or, by default,
// for the sampled loop (zero-order hold at the controller's sample time, poles mapped by
// z = exp(s Ts)), using Ackermann's formula on the augmented pair. The closed-loop eigenvalues
// are recomputed and returned so that a caller can check them.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"
#include "anfis/runtime/state_feedback.h"

namespace anfis::plant {

struct LinearModel {
  OperatingPoint op;
  Eigen::Matrix3d A;  // 1/s
  Eigen::Matrix3d B;  // columns: u1 (cm/(%.s)), u2 (cm/(%.s)), affine term (cm/s)
  Eigen::Matrix3d C;  // identity: all three levels are measured
  // The time constants of eq. (4): T12, T12', T23, T23', T3 (s).
  double T12 = 0, T12p = 0, T23 = 0, T23p = 0, T3 = 0;
};

// Eqs. (2)-(4) about `op`. Throws Error when two neighbouring levels are equal or h3 <= 0 (the
// square root is not differentiable there).
LinearModel Linearize(const PlantParameters& p, const OperatingPoint& op);

enum class ControlInput { kU1, kU2 };

struct ControlDesignOptions {
  ControlInput input = ControlInput::kU1;  // which valve the loop drives
  // Desired closed-loop poles of the augmented 4th-order system, continuous time (1/s);
  // complex poles must come in conjugate pairs.
  std::vector<std::complex<double>> poles_per_s = {-0.025, -0.03, -0.035, -0.04};
  bool discrete = true;        // design for the sampled loop (ZOH)
  double sample_time_s = 1.0;  // controller sample time

  bool IsValid(std::string* error) const;
};

struct ControlDesignSummary {
  Eigen::Vector4cd achieved_poles;  // eigenvalues of the closed loop (z-plane if discrete)
  double controllability_condition = 0;  // condition number of the augmented controllability matrix
  std::string BriefReport() const;
};

runtime::StateFeedbackGains<double> DesignStateFeedback(const PlantParameters& p,
                                                        const OperatingPoint& op,
                                                        const ControlDesignOptions& options,
                                                        ControlDesignSummary* summary = nullptr);

// The paper's published gains (section III): K_I = 0.2, K = (3.7707, 3.5659, 3.1659), designed
// for the paper's rig (k1 = 8); kept as a fixed option for comparison.
runtime::StateFeedbackGains<double> PaperGains();

}  // namespace anfis::plant
