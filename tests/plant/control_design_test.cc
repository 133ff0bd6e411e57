// State-feedback design (paper Fig. 3, eq. (24)): the achieved closed-loop eigenvalues, computed
// here from an independently assembled augmented system (the sampled plant by fine RK4 rather
// than a matrix exponential), equal the requested poles; a set point step on the linear loop
// settles with zero error; uncontrollable and invalid requests are rejected.
#include "anfis/plant/control_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"
#include "anfis/runtime/state_feedback.h"

namespace anfis::plant {
namespace {

using Gains = runtime::StateFeedbackGains<double>;
using Poles = std::vector<std::complex<double>>;

PlantParameters Default() { return LoadPlantParameters(kDefaultPlantFile); }

// x' = A x + B [u1 u2 1]^T over `dt` with the inputs held, by RK4 with n substeps.
Eigen::Vector3d IntegrateLinear(const LinearModel& m, Eigen::Vector3d x, double u1, double u2,
                                double dt, int n) {
  const Eigen::Vector3d drive = m.B * Eigen::Vector3d(u1, u2, 1.0);
  auto f = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return m.A * v + drive; };
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2),
                          k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

// The sampled pair (Ad, bd) of the input column `col`, from RK4 (no matrix exponential).
void SampledPair(const LinearModel& m, int col, double ts, Eigen::Matrix3d* ad,
                 Eigen::Vector3d* bd) {
  LinearModel lin = m;
  lin.B.setZero();
  for (int j = 0; j < 3; ++j) {
    ad->col(j) = IntegrateLinear(lin, Eigen::Vector3d::Unit(j), 0, 0, ts, 2000);
  }
  lin.B.col(col == 0 ? 0 : 1) = m.B.col(col);
  *bd = IntegrateLinear(lin, Eigen::Vector3d::Zero(), col == 0 ? 1 : 0, col == 0 ? 0 : 1, ts, 2000);
}

// Augmented closed loop [x; xi] under u = -K x + K_I xi, assembled independently of the library.
Eigen::Matrix4d ClosedLoop(const LinearModel& m, ControlInput input, const Gains& g, bool discrete,
                           double ts) {
  const int col = input == ControlInput::kU1 ? 0 : 1;
  Eigen::Matrix3d a = m.A;
  Eigen::Vector3d b = m.B.col(col);
  if (discrete) SampledPair(m, col, ts, &a, &b);
  Eigen::Matrix4d cl = Eigen::Matrix4d::Zero();
  const Eigen::RowVector3d k(g.k[0], g.k[1], g.k[2]);
  cl.topLeftCorner<3, 3>() = a - b * k;
  cl.block<3, 1>(0, 3) = b * g.k_i;
  cl(3, 2) = discrete ? -ts : -1.0;
  cl(3, 3) = discrete ? 1.0 : 0.0;
  return cl;
}

std::vector<std::complex<double>> Eigenvalues(const Eigen::Matrix4d& m) {
  Eigen::EigenSolver<Eigen::Matrix4d> es(m);
  std::vector<std::complex<double>> v(es.eigenvalues().data(), es.eigenvalues().data() + 4);
  return v;
}

// Every wanted pole has an eigenvalue within tol (and the counts match).
void ExpectSamePoles(std::vector<std::complex<double>> got, std::vector<std::complex<double>> want,
                     double tol) {
  ASSERT_EQ(got.size(), want.size());
  for (const auto& w : want) {
    auto best = std::min_element(got.begin(), got.end(),
                                 [&](auto a, auto b) { return std::abs(a - w) < std::abs(b - w); });
    EXPECT_LT(std::abs(*best - w), tol) << "wanted " << w << " nearest " << *best;
    got.erase(best);
  }
}

struct Case {
  ControlInput input;
  OperatingPoint op;
};

std::vector<Case> Cases(const PlantParameters& p) {
  return {{ControlInput::kU1, SolveOperatingPointForH3(p, 20.0, 10.0)},
          {ControlInput::kU1, SolveSteadyState(p, 80.0, 0.0)},
          {ControlInput::kU2, SolveOperatingPointForH3(p, 20.0, 10.0)},
          {ControlInput::kU2, SolveOperatingPointForH3WithU2(p, 20.0, 15.0)}};
}

TEST(ControlDesign, ContinuousDesignPlacesRequestedPoles) {
  const PlantParameters p = Default();
  const Poles requested_sets[] = {{-0.02, -0.03, -0.045, -0.06},
                                  {{-0.03, 0.01}, {-0.03, -0.01}, -0.05, -0.012}};
  for (const Case& c : Cases(p)) {
    for (const Poles& poles : requested_sets) {
      ControlDesignOptions o;
      o.input = c.input;
      o.discrete = false;
      o.poles_per_s = poles;
      ControlDesignSummary s;
      const Gains g = DesignStateFeedback(p, c.op, o, &s);
      const LinearModel m = Linearize(p, c.op);
      ExpectSamePoles(Eigenvalues(ClosedLoop(m, c.input, g, false, 0)), poles, 1e-9);
      ExpectSamePoles({s.achieved_poles.data(), s.achieved_poles.data() + 4}, poles, 1e-9);
      EXPECT_LT(s.max_pole_error, 1e-9);
      EXPECT_GT(s.controllability_condition, 1.0);
      EXPECT_LT(s.controllability_condition, 1e6);
    }
  }
}

TEST(ControlDesign, DiscreteDesignPlacesMappedPoles) {
  const PlantParameters p = Default();
  for (const Case& c : Cases(p)) {
    for (double ts : {0.5, 1.0, 5.0}) {
      ControlDesignOptions o;
      o.input = c.input;
      o.sample_time_s = ts;
      o.poles_per_s = {{-0.03, 0.015}, {-0.03, -0.015}, -0.02, -0.05};
      ControlDesignSummary s;
      const Gains g = DesignStateFeedback(p, c.op, o, &s);
      Poles z;
      for (const auto& sp : o.poles_per_s) z.push_back(std::exp(sp * ts));
      const LinearModel m = Linearize(p, c.op);
      // RK4-sampled plant: agreement to ~1e-10 limits the tolerance, not the design.
      ExpectSamePoles(Eigenvalues(ClosedLoop(m, c.input, g, true, ts)), z, 1e-8);
      ExpectSamePoles({s.achieved_poles.data(), s.achieved_poles.data() + 4}, z, 1e-10);
    }
  }
}

TEST(ControlDesign, ZeroOrderHoldMatchesIntegration) {
  const PlantParameters p = Default();
  const LinearModel m = Linearize(p, SolveOperatingPointForH3(p, 20.0, 10.0));
  Eigen::MatrixXd ad, bd;
  ZeroOrderHold(m.A, m.B, 2.0, &ad, &bd);
  for (int j = 0; j < 3; ++j) {
    LinearModel lin = m;
    lin.B.setZero();
    const Eigen::Vector3d col = IntegrateLinear(lin, Eigen::Vector3d::Unit(j), 0, 0, 2.0, 4000);
    EXPECT_LT((ad.col(j) - col).cwiseAbs().maxCoeff(), 1e-13);
  }
  // Affine column too: x0 = 0 with u = (0, 0, 1).
  const Eigen::Vector3d aff = IntegrateLinear(m, Eigen::Vector3d::Zero(), 0, 0, 2.0, 4000);
  EXPECT_LT((bd.col(2) - aff).cwiseAbs().maxCoeff(), 1e-13);
}

// The runtime controller on the sampled affine linear plant (absolute levels): the integrator
// absorbs the operating point, so a 2 cm step in h3's set point settles with zero error.
TEST(ControlDesign, LinearClosedLoopStepHasZeroSteadyStateError) {
  const PlantParameters p = Default();
  for (const Case& c : Cases(p)) {
    ControlDesignOptions o;
    o.input = c.input;
    const Gains g = DesignStateFeedback(p, c.op, o);
    const LinearModel m = Linearize(p, c.op);
    runtime::StateFeedbackConfig<double> cfg{g, o.sample_time_s, -1e9, 1e9, 0.0};
    runtime::StateFeedbackController<double> ctl(cfg);
    Eigen::Vector3d x(c.op.h[0], c.op.h[1], c.op.h[2]);
    const bool u1 = c.input == ControlInput::kU1;
    const double x0[3] = {x[0], x[1], x[2]};
    ctl.Reset(u1 ? c.op.u1_pct : c.op.u2_pct, x0);
    const double r = c.op.h[2] + 2.0;
    double u = 0;
    for (int k = 0; k < 3000; ++k) {
      const double xs[3] = {x[0], x[1], x[2]};
      u = ctl.Step(xs, r);
      x = IntegrateLinear(m, x, u1 ? u : c.op.u1_pct, u1 ? c.op.u2_pct : u, 1.0, 20);
    }
    EXPECT_NEAR(x[2], r, 1e-6);
    // The settled state is the linear model's steady state with h3 = r.
    const Eigen::Vector3d rate =
        m.A * x + m.B * Eigen::Vector3d(u1 ? u : c.op.u1_pct, u1 ? c.op.u2_pct : u, 1.0);
    EXPECT_LT(rate.cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(ControlDesign, UncontrollablePairIsRejected) {
  const PlantParameters p = Default();
  LinearModel m = Linearize(p, SolveOperatingPointForH3(p, 20.0, 10.0));
  // Pipe T2-T3 closed in the model: u1 cannot reach h3 (nor the integrator).
  m.A(1, 2) = m.A(2, 1) = 0;
  ControlDesignOptions o;
  for (bool discrete : {false, true}) {
    o.discrete = discrete;
    try {
      DesignStateFeedback(m, o);
      ADD_FAILURE() << "expected an Error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not controllable"), std::string::npos) << e.what();
    }
  }
  // u2 still reaches h3 and the integrator, but not tanks 1-2 (their modes stay): rejected too.
  o.input = ControlInput::kU2;
  EXPECT_THROW(DesignStateFeedback(m, o), Error);

  // Two identical decoupled modes cannot be moved apart by one input.
  Eigen::MatrixXd a = -0.1 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(2);
  EXPECT_THROW(PlacePoles(a, b, {-1.0, -2.0}), Error);
}

TEST(ControlDesign, InvalidOptionsAreRejected) {
  std::string why;
  ControlDesignOptions o;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  auto bad = o;
  bad.poles_per_s = {-0.1, -0.2, -0.3};
  EXPECT_FALSE(bad.IsValid(&why));
  bad.poles_per_s = {{-0.1, 0.1}, {-0.1, 0.2}, -0.3, -0.4};  // not a conjugate pair
  EXPECT_FALSE(bad.IsValid(&why));
  bad.poles_per_s = {0.01, -0.2, -0.3, -0.4};  // unstable
  EXPECT_FALSE(bad.IsValid(&why));
  bad = o;
  bad.dominant_poles_per_s = {-0.01};
  EXPECT_FALSE(bad.IsValid(&why));
  bad.dominant_poles_per_s = {{-0.01, 0.005}, {-0.01, 0.005}};  // not conjugate
  EXPECT_FALSE(bad.IsValid(&why));
  bad = o;
  bad.min_head_cm = -1;
  EXPECT_FALSE(bad.IsValid(&why));
  bad = o;
  bad.sample_time_s = 0;
  EXPECT_FALSE(bad.IsValid(&why));
  const PlantParameters p = Default();
  EXPECT_THROW(DesignStateFeedback(p, SolveOperatingPointForH3(p, 20.0, 10.0), bad), Error);
}

// Nonlinear eq. (1) by RK4 (n substeps per second), valves held over the sample.
Levels StepPlant(const PlantParameters& p, Levels h, double u1, double u2, int n) {
  PlantInput in;
  in.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * u1;
  in.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * u2;
  auto add = [](const Levels& a, const Levels& b, double s) {
    return Levels{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
  };
  const double dt = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    const Levels k1 = LevelRates(p, h, in), k2 = LevelRates(p, add(h, k1, dt / 2), in),
                 k3 = LevelRates(p, add(h, k2, dt / 2), in), k4 = LevelRates(p, add(h, k3, dt), in);
    for (int j = 0; j < 3; ++j) h[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return h;
}

// Default poles: the design model's two fastest open-loop poles stay, the slow pole and the
// integrator go to the dominant pair (docs/control.md).
TEST(ControlDesign, DefaultPolesKeepFastOpenLoopPoles) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveOperatingPointForH3(p, 20.0, 10.0);
  const LinearModel m = Linearize(p, op);
  Eigen::EigenSolver<Eigen::Matrix3d> es(m.A);
  std::vector<double> open;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(es.eigenvalues()[i].imag(), 0.0);
    open.push_back(es.eigenvalues()[i].real());
  }
  std::sort(open.begin(), open.end());
  ControlDesignOptions o;
  o.discrete = false;
  ControlDesignSummary s;
  const Gains g = DesignStateFeedback(p, op, o, &s);
  Poles want = {open[0], open[1]};
  want.insert(want.end(), o.dominant_poles_per_s.begin(), o.dominant_poles_per_s.end());
  ExpectSamePoles(Eigenvalues(ClosedLoop(m, ControlInput::kU1, g, false, 0)), want, 1e-9);
  // Keeping the fast modes needs far less gain than moving all four poles to the same band.
  ControlDesignOptions all = o;
  all.poles_per_s = {-0.01, -0.0125, -0.015, -0.02};
  const Gains moved = DesignStateFeedback(p, op, all);
  auto norm = [](const Gains& k) { return std::hypot(k.k[0], k.k[1], k.k[2]); };
  EXPECT_LT(2 * norm(g), norm(moved));
}

// The default u1 design keeps the valve inside 0-100 % for 2 cm and 5 cm set point steps either
// way on the linear loop at the paper's results operating point (u1 = 43.5 % there).
TEST(ControlDesign, DefaultDesignKeepsSetPointStepsInsideValveRange) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveOperatingPointForH3(p, 20.0, 10.0);
  const LinearModel m = Linearize(p, op);
  const Gains g = DesignStateFeedback(p, op, {});
  for (double step : {2.0, -2.0, 5.0, -5.0}) {
    runtime::StateFeedbackConfig<double> cfg{g, 1.0, -1e9, 1e9, 0.0};
    runtime::StateFeedbackController<double> ctl(cfg);
    Eigen::Vector3d x(op.h[0], op.h[1], op.h[2]);
    const double x0[3] = {x[0], x[1], x[2]};
    ctl.Reset(op.u1_pct, x0);
    double lo = op.u1_pct, hi = op.u1_pct, peak_error = 0;
    for (int k = 0; k < 2000; ++k) {
      const double xs[3] = {x[0], x[1], x[2]};
      const double u = ctl.Step(xs, op.h[2] + step);
      lo = std::min(lo, u);
      hi = std::max(hi, u);
      x = IntegrateLinear(m, x, u, op.u2_pct, 1.0, 10);
      peak_error = std::max(peak_error, (x[2] - op.h[2]) / step - 1);
    }
    EXPECT_GT(lo, 5.0) << "step " << step;
    EXPECT_LT(hi, 95.0) << "step " << step;
    EXPECT_LT(peak_error, 0.01) << "step " << step;  // overshoot below 1 % of the step
    EXPECT_NEAR(x[2], op.h[2] + step, 1e-6);
  }
}

// After reconfiguration (u1 = 0) the levels equalise and eq. (1) has no tangent model; the
// design raises the heads to min_head_cm. The gains hold h3 on the nonlinear plant: a set point
// step from the reconfigured steady state, and the hand-over from the u1 loop's operating point.
TEST(ControlDesign, ReconfiguredLoopOnU2StabilisesNonlinearPlant) {
  const PlantParameters p = Default();
  const OperatingPoint op0 = SolveOperatingPointForH3WithU2(p, 20.0, 0.0);
  ControlDesignOptions o;
  o.input = ControlInput::kU2;
  ControlDesignSummary s;
  const Gains g = DesignStateFeedback(p, op0, o, &s);
  const LinearModel& dm = s.design_model;
  EXPECT_NEAR(dm.op.h[0] - dm.op.h[1], o.min_head_cm, 1e-12);
  EXPECT_NEAR(dm.op.h[1] - dm.op.h[2], o.min_head_cm, 1e-12);
  EXPECT_EQ(dm.op.h[2], op0.h[2]);
  Poles z;
  for (const auto& sp : RequestedPoles(dm, o)) z.push_back(std::exp(sp));
  ExpectSamePoles(Eigenvalues(ClosedLoop(dm, ControlInput::kU2, g, true, 1.0)), z, 1e-8);

  const OperatingPoint opR = SolveOperatingPointForH3(p, 20.0, 10.0);
  struct Run {
    Levels h;
    double u0, r;
  };
  for (const Run& run : {Run{op0.h, op0.u2_pct, 22.0}, Run{opR.h, opR.u2_pct, 20.0}}) {
    runtime::StateFeedbackController<double> ctl({g, 1.0, 0.0, 100.0, 0.0});
    Levels h = run.h;
    ctl.Reset(run.u0, h.data());
    double u = 0, worst = 0;
    for (int k = 0; k < 1500; ++k) {
      u = ctl.Step(h.data(), run.r);
      h = StepPlant(p, h, 0.0, u, 10);
      worst = std::max(worst, std::fabs(h[2] - run.r));
    }
    EXPECT_NEAR(h[2], run.r, 1e-3);
    EXPECT_LT(worst, 2.5);  // no overshoot beyond the step (2 cm) or deep dip at the hand-over
    // Steady state: the u2 flow equals the outflow of tank 3.
    const double q3 = p.beta3 * p.a3_cm2 * std::sqrt(2 * p.gravity_cm_s2 * run.r);
    EXPECT_NEAR(p.k2_cm3_per_pct_s * u, q3, 0.05);
  }
}

// docs/control.md: the paper's gains stabilise the default plant at the results operating point,
// but the slow pair is lightly damped (zeta < 0.2).
TEST(ControlDesign, PaperGainsOnDefaultPlantStableButLightlyDamped) {
  const PlantParameters p = Default();
  const LinearModel m = Linearize(p, SolveOperatingPointForH3(p, 20.0, 10.0));
  double min_zeta = 1;
  for (const auto& ev : Eigenvalues(ClosedLoop(m, ControlInput::kU1, PaperGains(), false, 0))) {
    EXPECT_LT(ev.real(), 0);
    min_zeta = std::min(min_zeta, -ev.real() / std::abs(ev));
  }
  EXPECT_LT(min_zeta, 0.2);
  EXPECT_GT(min_zeta, 0.05);
}

TEST(ControlDesign, PaperGainsAreThePublishedValues) {
  const Gains g = PaperGains();
  EXPECT_EQ(g.k_i, 0.2);
  EXPECT_EQ(g.k[0], 3.7707);
  EXPECT_EQ(g.k[1], 3.5659);
  EXPECT_EQ(g.k[2], 3.1659);
}

}  // namespace
}  // namespace anfis::plant
