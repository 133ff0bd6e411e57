// State feedback with integral action by pole placement (paper section III, Fig. 3, eq. (24)).
#include "anfis/plant/control_design.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::plant {

namespace {

constexpr double kMaxControllabilityCondition = 1e12;

bool ComplexLess(const std::complex<double>& a, const std::complex<double>& b) {
  if (a.real() != b.real()) return a.real() < b.real();
  return a.imag() < b.imag();
}

// True when every non-real value has its conjugate (with the same multiplicity).
bool ConjugatePairs(const std::vector<std::complex<double>>& poles) {
  std::vector<bool> used(poles.size(), false);
  for (std::size_t i = 0; i < poles.size(); ++i) {
    const std::complex<double> p = poles[i];
    const double tol = 1e-9 * std::max(std::abs(p), 1e-300);
    if (std::fabs(p.imag()) <= tol || used[i]) continue;
    bool found = false;
    for (std::size_t j = 0; j < poles.size(); ++j) {
      if (j == i || used[j]) continue;
      if (std::abs(poles[j] - std::conj(p)) <= tol) {
        used[i] = used[j] = true;
        found = true;
        break;
      }
    }
    if (!found) return false;
  }
  return true;
}

std::string PoleList(const Eigen::Vector4cd& p) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    if (i) s += ", ";
    s += FormatSignificant(p[i].real(), 6);
    if (p[i].imag() != 0) {
      s += (p[i].imag() > 0 ? "+" : "-") + FormatSignificant(std::fabs(p[i].imag()), 6) + "i";
    }
  }
  return s;
}

}  // namespace

void ZeroOrderHold(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double sample_time_s,
                   Eigen::MatrixXd* ad, Eigen::MatrixXd* bd) {
  ANFIS_CHECK(a.rows() == a.cols() && b.rows() == a.rows()) << "ZeroOrderHold: bad dimensions";
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0)) {
    throw Error("zero-order hold", "sample time must be finite and > 0 s");
  }
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + m, n + m);
  block.topLeftCorner(n, n) = a * sample_time_s;
  block.topRightCorner(n, m) = b * sample_time_s;
  const Eigen::MatrixXd e = block.exp();
  *ad = e.topLeftCorner(n, n);
  *bd = e.topRightCorner(n, m);
}

Eigen::RowVectorXd PlacePoles(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                              const std::vector<std::complex<double>>& poles,
                              double* controllability_condition) {
  const Eigen::Index n = a.rows();
  ANFIS_CHECK(a.cols() == n && b.size() == n && static_cast<Eigen::Index>(poles.size()) == n)
      << "PlacePoles: dimensions of a, b and poles disagree";
  if (!a.allFinite() || !b.allFinite()) throw Error("pole placement", "non-finite system matrix");
  if (!ConjugatePairs(poles)) {
    throw Error("pole placement", "complex poles must come in conjugate pairs");
  }
  // Frequency scaling: a - b K = w (a/w - (b/w) K), so the gain is the same on (a/w, b/w) with
  // poles p/w, and the powers of a/w in the controllability matrix stay near unit size.
  double w = a.cwiseAbs().rowwise().sum().maxCoeff();
  for (const auto& p : poles) w = std::max(w, std::abs(p));
  if (!(w > 0)) w = 1;
  const Eigen::MatrixXd as = a / w;
  const Eigen::VectorXd bs = b / w;

  Eigen::MatrixXd wc(n, n);
  wc.col(0) = bs;
  for (Eigen::Index k = 1; k < n; ++k) wc.col(k) = as * wc.col(k - 1);
  // Row (state scaling) then column equilibration: wc = R^-1 we C^-1.
  Eigen::VectorXd row_scale(n), col_scale(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = wc.row(i).norm();
    row_scale[i] = r > 0 ? 1 / r : 0;
  }
  Eigen::MatrixXd we = row_scale.asDiagonal() * wc;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double c = we.col(j).norm();
    col_scale[j] = c > 0 ? 1 / c : 0;
  }
  we = we * col_scale.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(we);
  const Eigen::VectorXd sv = svd.singularValues();
  const double cond = sv[n - 1] > 0 ? sv[0] / sv[n - 1] : std::numeric_limits<double>::infinity();
  if (controllability_condition) *controllability_condition = cond;
  if (!(cond <= kMaxControllabilityCondition)) {
    throw Error("pole placement",
                "the pair is not controllable: the equilibrated controllability matrix has "
                "condition number " +
                    FormatSignificant(cond, 6) + " (limit " +
                    FormatSignificant(kMaxControllabilityCondition, 6) + ")");
  }

  // Ackermann: K = e_n^T Wc^-1 phi(a), phi the desired characteristic polynomial.
  Eigen::MatrixXcd phi = Eigen::MatrixXcd::Identity(n, n);
  for (const auto& p : poles) {
    phi = phi * (as.cast<std::complex<double>>() - (p / w) * Eigen::MatrixXcd::Identity(n, n));
  }
  Eigen::VectorXd en = Eigen::VectorXd::Zero(n);
  en[n - 1] = 1;
  // e_n^T Wc^-1 = e_n^T C we^-1 R = c_n (we^-T e_n)^T R.
  const Eigen::VectorXd y = we.transpose().fullPivLu().solve(en);
  const Eigen::RowVectorXd last_row =
      col_scale[n - 1] * (y.array() * row_scale.array()).matrix().transpose();
  const Eigen::RowVectorXd k = last_row * phi.real();
  if (!k.allFinite()) throw Error("pole placement", "gain is not finite");
  return k;
}

const char* ToString(ControlInput input) { return input == ControlInput::kU1 ? "u1" : "u2"; }

bool ControlDesignOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  auto check_poles = [&](const std::vector<std::complex<double>>& poles, const char* name) {
    for (const auto& p : poles) {
      if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) {
        return fail(std::string(name) + ": poles must be finite");
      }
      if (!(p.real() < 0)) {
        return fail(std::string(name) + ": poles must lie in the open left half plane (Re < 0)");
      }
    }
    if (!ConjugatePairs(poles)) {
      return fail(std::string(name) + ": complex poles must come in conjugate pairs");
    }
    return true;
  };
  if (input != ControlInput::kU1 && input != ControlInput::kU2) return fail("unknown input");
  if (!poles_per_s.empty()) {
    if (poles_per_s.size() != 4) {
      return fail("poles_per_s must be empty or hold 4 poles (3 levels + integrator), got " +
                  std::to_string(poles_per_s.size()));
    }
    if (!check_poles(poles_per_s, "poles_per_s")) return false;
  } else {
    if (dominant_poles_per_s.size() != 2) {
      return fail("dominant_poles_per_s must hold 2 poles, got " +
                  std::to_string(dominant_poles_per_s.size()));
    }
    if (!check_poles(dominant_poles_per_s, "dominant_poles_per_s")) return false;
  }
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0)) {
    return fail("sample_time_s must be finite and > 0");
  }
  if (!(std::isfinite(min_head_cm) && min_head_cm >= 0)) {
    return fail("min_head_cm must be finite and >= 0");
  }
  return true;
}

std::vector<std::complex<double>> RequestedPoles(const LinearModel& model,
                                                 const ControlDesignOptions& options) {
  if (!options.poles_per_s.empty()) return options.poles_per_s;
  // A is tridiagonal with off-diagonal products > 0, hence similar to a symmetric matrix: its
  // eigenvalues are real; the two fastest are kept, since moving them costs gain and noise.
  const Eigen::Vector3cd open = SortedEigenvalues(model.A);
  return {open[0].real(), open[1].real(), options.dominant_poles_per_s[0],
          options.dominant_poles_per_s[1]};
}

AugmentedSystem Augment(const LinearModel& model, ControlInput input, bool discrete,
                        double sample_time_s) {
  const Eigen::Vector3d b = model.B.col(input == ControlInput::kU1 ? 0 : 1);
  AugmentedSystem s;
  s.a.setZero();
  s.b.setZero();
  if (!discrete) {
    s.a.topLeftCorner<3, 3>() = model.A;
    s.a(3, 2) = -1;  // xi' = r - h3
    s.b.head<3>() = b;
    return s;
  }
  Eigen::MatrixXd ad, bd;
  ZeroOrderHold(model.A, b, sample_time_s, &ad, &bd);
  s.a.topLeftCorner<3, 3>() = ad;
  s.a(3, 2) = -sample_time_s;  // xi[k+1] = xi[k] + Ts (r - x3[k])
  s.a(3, 3) = 1;
  s.b.head<3>() = bd.col(0);
  return s;
}

Eigen::Matrix4d ClosedLoopMatrix(const AugmentedSystem& sys,
                                 const runtime::StateFeedbackGains<double>& gains) {
  const Eigen::RowVector4d ka(gains.k[0], gains.k[1], gains.k[2], -gains.k_i);
  return sys.a - sys.b * ka;
}

namespace {
template <int N>
Eigen::Matrix<std::complex<double>, N, 1> Sorted(const Eigen::Matrix<double, N, N>& m) {
  const Eigen::EigenSolver<Eigen::Matrix<double, N, N>> es(m, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw Error("eigenvalues", "EigenSolver did not converge");
  Eigen::Matrix<std::complex<double>, N, 1> v = es.eigenvalues();
  std::sort(v.data(), v.data() + N, ComplexLess);
  return v;
}
}  // namespace

Eigen::Vector4cd SortedEigenvalues(const Eigen::Matrix4d& m) { return Sorted<4>(m); }
Eigen::Vector3cd SortedEigenvalues(const Eigen::Matrix3d& m) { return Sorted<3>(m); }

std::string ControlDesignSummary::BriefReport() const {
  const auto g = [](double v) { return FormatSignificant(v, 6); };
  std::string s =
      std::string(ToString(input)) + " loop, " + (discrete ? "discrete" : "continuous") + " design";
  if (discrete) s += " (Ts = " + g(sample_time_s) + " s)";
  s += ": K = [" + g(gains.k[0]) + ", " + g(gains.k[1]) + ", " + g(gains.k[2]) +
       "] %/cm, K_I = " + g(gains.k_i) + " %/(cm.s); closed-loop poles " +
       (discrete ? "(z) " : "(1/s) ") + PoleList(achieved_poles) + "; max pole error " +
       g(max_pole_error) + "; controllability condition " + g(controllability_condition);
  return s;
}

runtime::StateFeedbackGains<double> DesignStateFeedback(const LinearModel& model,
                                                        const ControlDesignOptions& options,
                                                        ControlDesignSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("control design", error);
  if (!model.A.allFinite() || !model.B.allFinite()) {
    throw Error("control design", "linear model is not finite");
  }
  const double ts = options.sample_time_s;
  const AugmentedSystem sys = Augment(model, options.input, options.discrete, ts);

  std::vector<std::complex<double>> requested = RequestedPoles(model, options);
  Eigen::RowVectorXd ka;
  double cond = 0;
  try {
    if (options.discrete) {
      // Delta form: a_d - b_d K = I + Ts ((a_d - I)/Ts - (b_d/Ts) K), so the same K places
      // (z - 1)/Ts on the delta pair, which keeps the continuous pair's conditioning.
      for (auto& p : requested) p = std::exp(p * ts);
      std::vector<std::complex<double>> delta;
      for (const auto& z : requested) delta.push_back((z - 1.0) / ts);
      const Eigen::Matrix4d a_delta = (sys.a - Eigen::Matrix4d::Identity()) / ts;
      ka = PlacePoles(a_delta, sys.b / ts, delta, &cond);
    } else {
      ka = PlacePoles(sys.a, sys.b, requested, &cond);
    }
  } catch (const Error& e) {
    throw Error("control design", std::string("augmented system [h1 h2 h3 xi] with input ") +
                                      ToString(options.input) + ": " + e.what_only());
  }

  runtime::StateFeedbackGains<double> gains{{ka[0], ka[1], ka[2]}, -ka[3]};
  const Eigen::Matrix4d closed = ClosedLoopMatrix(sys, gains);
  const Eigen::Vector4cd achieved = SortedEigenvalues(closed);
  std::sort(requested.begin(), requested.end(), ComplexLess);
  Eigen::Vector4cd want;
  for (int i = 0; i < 4; ++i) want[i] = requested[static_cast<std::size_t>(i)];
  // Nearest-match error, robust to the order of nearly equal poles.
  double max_error = 0;
  for (int i = 0; i < 4; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 4; ++j) best = std::min(best, std::abs(achieved[i] - want[j]));
    max_error = std::max(max_error, best);
  }
  for (int i = 0; i < 4; ++i) {
    const bool stable = options.discrete ? std::abs(achieved[i]) < 1 : achieved[i].real() < 0;
    if (!stable) {
      throw Error("control design", "the designed closed loop is not stable (poles " +
                                        PoleList(achieved) + "); requested " + PoleList(want));
    }
  }
  if (summary) {
    summary->input = options.input;
    summary->design_model = model;
    summary->open_loop_poles = SortedEigenvalues(model.A);
    summary->discrete = options.discrete;
    summary->sample_time_s = ts;
    summary->gains = gains;
    summary->closed_loop = closed;
    summary->requested_poles = want;
    summary->achieved_poles = achieved;
    summary->max_pole_error = max_error;
    summary->controllability_condition = cond;
  }
  return gains;
}

runtime::StateFeedbackGains<double> DesignStateFeedback(const PlantParameters& p,
                                                        const OperatingPoint& op,
                                                        const ControlDesignOptions& options,
                                                        ControlDesignSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("control design", error);
  // Raise small heads to min_head_cm, keeping H3 and the flow direction (see the header).
  const double floor = options.min_head_cm;
  OperatingPoint design_op = op;
  if (design_op.h[2] < floor) design_op.h[2] = floor;
  for (int i = 1; i >= 0; --i) {
    const double head = op.h[i] - op.h[i + 1];
    if (std::fabs(head) < floor || design_op.h[i + 1] != op.h[i + 1]) {
      const double raised = std::fabs(head) >= floor ? head : (head < 0 ? -floor : floor);
      design_op.h[i] = design_op.h[i + 1] + raised;
    }
  }
  return DesignStateFeedback(Linearize(p, design_op), options, summary);
}

runtime::StateFeedbackGains<double> PaperGains() { return {{3.7707, 3.5659, 3.1659}, 0.2}; }

}  // namespace anfis::plant
