// Linearisation of eq. (1) (eqs. (2)-(4)) and state-feedback design with integral action by pole
// placement (paper section III, Fig. 3; eq. (24) for the reconfigured loop on u2).
//
// Linear model about an operating point (X0, U0), in absolute variables as the paper writes it:
//   dX/dt = A X + B U,  U = [u1 u2 1]^T,  Y = C X          (eqs. (2), (3))
// with A and B(:, 1:2) of eq. (4) and the time constants T12, T12', T23, T23', T3 given there.
// The third column of B is the affine term, computed as B(:,3) = f(X0, U0) - A X0 - B(:,1:2) U0,
// so that the linear model is *exact at the operating point*: A X0 + B U0 = f(X0, U0) (zero when
// the point is a steady state). For the drain-free model it equals
//   ( -(H1-H2)/T12,  (H1-H2)/T12' - (H2-H3)/T23,  (H2-H3)/T23' - H3/T3 )   in cm/s,
// which is eq. (4)'s third column with sqrt(H1-H2) etc. replaced by (H1-H2): the paper's print is
// dimensionally wrong (1/s * sqrt(cm)) and the Taylor expansion gives the heads themselves. Flows
// reverse when a downstream level is higher; the signed square root's slope 1/(2 sqrt|dh|) is
// used, so T12 etc. are always positive. Units: levels cm, valve commands %, time s.
//
// Gains: the augmented system x_a = [h1 h2 h3 xi], xi' = r - h3, with the control law of
// runtime/state_feedback.h, u = -K x + K_I xi, is given the requested closed-loop poles
// (continuous time, 1/s) either in continuous time or, by default, for the sampled loop:
// zero-order hold of the plant at the controller's sample time Ts, the integrator as the runtime
// discretises it (xi[k+1] = xi[k] + Ts (r - x3[k])), poles mapped by z = exp(s Ts). Pole placement
// is Ackermann's formula applied to a frequency-scaled, equilibrated pair (the discrete pair in
// delta form (Ad - I)/Ts, which has the same gain and is far better conditioned than Ad near I);
// the closed-loop eigenvalues are recomputed from the closed-loop matrix and returned. By default
// the two fast open-loop poles are kept and only the slow pole and the integrator are moved, to a
// dominant pair; at equal levels (u1 = 0 after reconfiguration) the heads are raised to
// min_head_cm for the design. The choice and its numbers: docs/control.md.
//
// u1 drives tank 1 (the normal loop); u2 drives tank 3 (eq. (24), the loop after
// reconfiguration). Everything here is host code: it allocates and throws anfis::Error.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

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

// Head differences (cm) below which Linearize refuses: the square root's slope 1/(2 sqrt|dh|) is
// infinite at equal levels, and below the steady-state solver's resolution it is meaningless.
inline constexpr double kMinLinearizationHeadCm = 1e-6;

// Eqs. (2)-(4) about `op` (no drains, no disturbance inflows). Throws Error when
// |H1 - H2| or |H2 - H3| < kMinLinearizationHeadCm or H3 < kMinLinearizationHeadCm, or when a
// level is not finite.
LinearModel Linearize(const PlantParameters& p, const OperatingPoint& op);

// Zero-order-hold discretisation over `sample_time_s`: x[k+1] = Ad x[k] + Bd u[k] for dx/dt =
// A x + B u with u constant over the sample (exponential of the block matrix [A B; 0 0] Ts).
void ZeroOrderHold(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double sample_time_s,
                   Eigen::MatrixXd* ad, Eigen::MatrixXd* bd);

// Single-input pole placement: the row vector K such that eig(a - b K) = poles (complex poles
// in conjugate pairs). Throws Error when (a, b) is uncontrollable: the condition number of the
// equilibrated controllability matrix exceeds 1e12 (returned in `controllability_condition`).
Eigen::RowVectorXd PlacePoles(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                              const std::vector<std::complex<double>>& poles,
                              double* controllability_condition = nullptr);

enum class ControlInput { kU1, kU2 };
const char* ToString(ControlInput input);  // "u1", "u2"

struct ControlDesignOptions {
  ControlInput input = ControlInput::kU1;  // which valve the loop drives
  // Closed-loop poles of the augmented 4th-order system, continuous time (1/s): exactly 4, complex
  // ones in conjugate pairs, all with Re < 0. Empty (the default): keep the design model's two
  // fastest open-loop poles and place the slowest open-loop pole and the integrator at
  // `dominant_poles_per_s` (the choice and its numbers are in docs/control.md).
  std::vector<std::complex<double>> poles_per_s;
  // The dominant pair used when poles_per_s is empty: omega_n = 0.0112 rad/s, zeta = 0.894.
  std::vector<std::complex<double>> dominant_poles_per_s = {{-0.01, 0.005}, {-0.01, -0.005}};
  bool discrete = true;        // design for the sampled loop (ZOH)
  double sample_time_s = 1.0;  // controller sample time
  // Heads |H1-H2|, |H2-H3| and H3 below this are raised to it (sign kept, equal levels taken in
  // the normal 1 -> 2 -> 3 direction) before linearising for the design: the square root's slope
  // is infinite at equal levels (the reconfigured plant with u1 = 0 settles at H1 = H2 = H3), and
  // head differences below the level sensors' noise (0.05 cm) carry no information. The design
  // model is returned in the summary. Only the (PlantParameters, OperatingPoint) overload uses it.
  double min_head_cm = 0.05;

  bool IsValid(std::string* error) const;
};

// The augmented open loop x_a = [h1 h2 h3 xi]: x_a' = a x_a + b u + e4 r (continuous) or
// x_a[k+1] = a x_a[k] + b u[k] + Ts e4 r[k] (discrete, ZOH plant, Euler integrator as in
// runtime/state_feedback.h).
struct AugmentedSystem {
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
};
AugmentedSystem Augment(const LinearModel& model, ControlInput input, bool discrete,
                        double sample_time_s);

// The closed-loop matrix a - b [K, -K_I] of the augmented system under u = -K x + K_I xi.
Eigen::Matrix4d ClosedLoopMatrix(const AugmentedSystem& sys,
                                 const runtime::StateFeedbackGains<double>& gains);

// Eigenvalues sorted by real part, then imaginary part.
Eigen::Vector4cd SortedEigenvalues(const Eigen::Matrix4d& m);
Eigen::Vector3cd SortedEigenvalues(const Eigen::Matrix3d& m);

// The 4 closed-loop poles (1/s) that `options` asks for on `model`: poles_per_s, or, when it is
// empty, the two fastest open-loop poles of model.A plus dominant_poles_per_s.
std::vector<std::complex<double>> RequestedPoles(const LinearModel& model,
                                                 const ControlDesignOptions& options);

struct ControlDesignSummary {
  ControlInput input = ControlInput::kU1;
  LinearModel design_model;  // the (possibly head-regularised) model the gains were designed on
  Eigen::Vector3cd open_loop_poles = Eigen::Vector3cd::Zero();  // eig(A), 1/s, sorted
  bool discrete = true;
  double sample_time_s = 0;
  runtime::StateFeedbackGains<double> gains{};
  Eigen::Matrix4d closed_loop = Eigen::Matrix4d::Zero();        // a - b [K, -K_I]
  Eigen::Vector4cd requested_poles = Eigen::Vector4cd::Zero();  // z-plane if discrete, sorted
  Eigen::Vector4cd achieved_poles = Eigen::Vector4cd::Zero();   // eig(closed_loop), sorted
  double max_pole_error = 0;             // max |achieved - requested| (1/s, or dimensionless in z)
  double controllability_condition = 0;  // of the equilibrated augmented controllability matrix
  std::string BriefReport() const;
};

// Designs the gains on a given linear model. Throws Error on invalid options, an uncontrollable
// augmented pair, or an achieved closed loop that is not stable.
runtime::StateFeedbackGains<double> DesignStateFeedback(const LinearModel& model,
                                                        const ControlDesignOptions& options,
                                                        ControlDesignSummary* summary = nullptr);

// Linearize(p, op') with op' = op after the min_head_cm regularisation, then the design above.
runtime::StateFeedbackGains<double> DesignStateFeedback(const PlantParameters& p,
                                                        const OperatingPoint& op,
                                                        const ControlDesignOptions& options,
                                                        ControlDesignSummary* summary = nullptr);

// The paper's published gains (section III): K_I = 0.2, K = (3.7707, 3.5659, 3.1659), designed
// for the paper's rig (k1 = 8); kept as a fixed option for comparison (docs/control.md).
runtime::StateFeedbackGains<double> PaperGains();

}  // namespace anfis::plant
