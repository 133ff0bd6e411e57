// Closed loop on the simulated rig (issue section 3.3): set point tracking with zero
// steady-state error, stuck at maximum overflowing tank 1 unless the interlock isolates CV1, and
// u2 alone holding h3 after the reconfiguration, for every CV1 fault. Noise-free sensors unless
// a test says otherwise, so that the bounds are tight; the expected levels come from the
// steady-state solvers and from the orifice law written out here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/plant/control_design.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/scenario.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::plant {
namespace {

Scenario Base(double duration_s) {
  Scenario s;
  s.name = "closed-loop-test";
  s.plant = LoadPlantParameters(kDefaultPlantFile);
  s.duration_s = duration_s;
  s.control.set_points = {{0.0, 20.0}};
  s.control.u2_held_pct = 10.0;
  return s;
}

ScenarioEvent Fault(double t_s, ValveFault f) {
  ScenarioEvent e;
  e.t_s = t_s;
  e.type = EventType::kValveFault;
  e.valve_fault = f;
  return e;
}

ScenarioEvent Reconfigure(double t_s) {
  ScenarioEvent e;
  e.t_s = t_s;
  e.type = EventType::kReconfigure;
  return e;
}

// The value of `column` at time t (the trace is regular, starting at 0).
double At(const Log& log, const std::string& column, double t_s) {
  const size_t row = static_cast<size_t>(std::llround(t_s / log.SampleTime()));
  return log.Column(column).at(row);
}

// Largest |column - value| over rows with from_s <= t < to_s.
double MaxDeviation(const Log& log, const std::string& column, double value, double from_s,
                    double to_s = 1e300) {
  const auto& t = log.Column("t_s");
  const auto& c = log.Column(column);
  double worst = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= from_s && t[i] < to_s) worst = std::max(worst, std::fabs(c[i] - value));
  }
  return worst;
}

// V3's outflow at level h (cm^3/s).
double Q3(const PlantParameters& p, double h_cm) {
  return p.beta3 * p.a3_cm2 * std::sqrt(2 * p.gravity_cm_s2 * h_cm);
}

TEST(ClosedLoop, SetPointStepSettlesWithZeroSteadyStateError) {
  Scenario s = Base(3000);
  s.control.set_points = {{0.0, 20.0}, {100.0, 25.0}};
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  // Before the step the loop sits on its operating point.
  EXPECT_LT(MaxDeviation(log, "h3_true_cm", 20.0, 0, 100), 1e-9);
  // The step is taken: h3 passes 24 cm within 600 s of it.
  EXPECT_GT(At(log, "h3_true_cm", 700), 24.0);
  // After settling, no steady-state error: the integrator removed it.
  EXPECT_LT(MaxDeviation(log, "h3_true_cm", 25.0, 2000), 1e-3);
  // And the plant is at the steady state the solver gives for h3 = 25 cm with u2 at 10 %.
  const OperatingPoint op = SolveOperatingPointForH3(s.plant, 25.0, 10.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sum.final_levels_cm[i], op.h[i], 2e-3) << "tank " << i;
  EXPECT_NEAR(At(log, "u1_cmd_pct", 3000), op.u1_pct, 0.01);
  EXPECT_FALSE(sum.overflowed);
  EXPECT_EQ(sum.reconfigured_at_s, -1);
}

TEST(ClosedLoop, StepDownAndPaperGainsAlsoTrack) {
  // The paper's gains were designed for its k1 = 8 rig; on the self-consistent plant they are
  // slower, but the integral action still removes the steady-state error.
  Scenario s = Base(6000);
  s.control.set_points = {{0.0, 20.0}, {100.0, 15.0}};
  s.control.u1_gains.source = GainSource::kPaper;
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  EXPECT_LT(MaxDeviation(log, "h3_true_cm", 15.0, 5000), 1e-2);
  EXPECT_EQ(sum.u1_gains.k_i, PaperGains().k_i);
}

TEST(ClosedLoop, NoisyMeasurementsStillTrackOnAverage) {
  Scenario s = Base(3000);
  s.control.set_points = {{0.0, 20.0}, {100.0, 25.0}};
  for (auto& sensor : s.sim.sensors) {
    sensor.noise_std_cm = 0.05;
    sensor.quantize = true;
  }
  const Log log = RunScenario(s);
  const auto& t = log.Column("t_s");
  const auto& h3 = log.Column("h3_true_cm");
  double mean = 0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= 2000) {
      mean += h3[i];
      ++n;
    }
  }
  mean /= n;
  EXPECT_NEAR(mean, 25.0, 0.01);
  EXPECT_LT(MaxDeviation(log, "h3_true_cm", 25.0, 2000), 0.15);
}

TEST(ClosedLoop, DrainDisturbanceIsRejected) {
  Scenario s = Base(3000);
  ScenarioEvent drain;
  drain.t_s = 200;
  drain.type = EventType::kDrain;
  drain.index = 1;
  drain.on = true;
  s.events = {drain};
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  EXPECT_LT(At(log, "h3_true_cm", 400), 19.9);  // the drain pulled h3 down
  EXPECT_LT(MaxDeviation(log, "h3_true_cm", 20.0, 2500), 1e-3);
  // u1 settles where the solver says the open drain needs it.
  PlantInput open;
  open.drain_open = {false, true, false};
  const OperatingPoint op = SolveOperatingPointForH3(s.plant, 20.0, 10.0, open);
  EXPECT_NEAR(At(log, "u1_cmd_pct", 3000), op.u1_pct, 0.01);
  EXPECT_GT(op.u1_pct, SolveOperatingPointForH3(s.plant, 20.0, 10.0).u1_pct + 1.0);
}

TEST(ClosedLoop, StuckAtMaximumOverflowsTankOneWithoutTheInterlock) {
  Scenario s = Base(2000);
  s.events = {Fault(150, ValveFault::kStuckAtMaximum)};
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  // The loop sees h3 rise and closes its command, but the valve stays open.
  EXPECT_EQ(At(log, "u1_cmd_pct", 600), 0.0);
  EXPECT_EQ(At(log, "cv1_pos_pct", 600), 100.0);
  EXPECT_TRUE(sum.overflowed);
  EXPECT_EQ(sum.final_levels_cm[0], s.plant.tank_height_cm);
  EXPECT_GT(sum.spill_per_tank_cm3[0], 1e4);
  // Tank 1 spills at the rate the clamped chain cannot pass on: at the end CV1 feeds
  // k1 * 100 % while q12 carries beta12 a12 sqrt(2 g (h1 - h2)).
  const double h2 = sum.final_levels_cm[1];
  const double q12 = s.plant.beta12 * s.plant.a12_cm2 *
                     std::sqrt(2 * s.plant.gravity_cm_s2 * (s.plant.tank_height_cm - h2));
  const double spill_rate = At(log, "spill_cm3", 2000) - At(log, "spill_cm3", 1999);
  EXPECT_NEAR(spill_rate, 100 * s.plant.k1_cm3_per_pct_s - q12, 0.5);
  EXPECT_LT(std::fabs(sum.volume_balance_error_cm3), 1e-9 * sum.ledger.inflow_cm3);
}

TEST(ClosedLoop, PaperResultsReconfigurationHoldsH3WithU2Alone) {
  Scenario s = Base(1500);
  s.events = {Fault(150, ValveFault::kStuckAtMaximum), Reconfigure(160)};
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  EXPECT_EQ(sum.reconfigured_at_s, 160);
  EXPECT_EQ(sum.cv1_fault, ValveFault::kStuckAtMaximum);
  EXPECT_FALSE(sum.overflowed);
  EXPECT_EQ(sum.total_spill_cm3, 0);
  for (double h : sum.peak_levels_cm) EXPECT_LT(h, 30.0);
  // Before: the u1 loop; after: pump off, u1 stopped, CV2 driven by the u2 loop.
  EXPECT_EQ(At(log, "control_mode", 159), 0);
  EXPECT_EQ(At(log, "control_mode", 160), 1);
  EXPECT_EQ(At(log, "pump1_on", 159), 1);
  EXPECT_EQ(At(log, "pump1_on", 160), 0);
  EXPECT_EQ(MaxDeviation(log, "u1_pct", 0.0, 160), 0.0);
  EXPECT_EQ(MaxDeviation(log, "u1_loop_ma", 4.0, 160), 0.0);
  // Bumpless: the u2 loop starts from the held 10 %.
  EXPECT_NEAR(At(log, "u2_cmd_pct", 160), 10.0, 1e-9);
  // u2 alone brings h3 back and holds it; with no flow through tanks 1 and 2 their levels meet
  // h3's, and CV2 carries exactly what V3 lets out at 20 cm.
  EXPECT_LT(MaxDeviation(log, "h3_true_cm", 20.0, 1000), 2e-3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sum.final_levels_cm[i], 20.0, 2e-3);
  EXPECT_NEAR(At(log, "u2_cmd_pct", 1500), Q3(s.plant, 20.0) / s.plant.k2_cm3_per_pct_s, 0.02);
  EXPECT_LT(std::fabs(sum.volume_balance_error_cm3), 1e-9 * sum.ledger.inflow_cm3);
}

TEST(ClosedLoop, EveryFaultIsAccommodatedByTheU2Loop) {
  for (ValveFault f : {ValveFault::kStuckAtMinimum, ValveFault::kStuckAtMaximum,
                       ValveFault::kStuckAtLastPosition, ValveFault::kControllerFailure}) {
    SCOPED_TRACE(ValveFaultName(f));
    Scenario s = Base(1500);
    s.sim.cv1.lag_time_constant_s = 2.0;
    s.events = {Fault(150, f), Reconfigure(184)};
    ScenarioSummary sum;
    const Log log = RunScenario(s, &sum);
    EXPECT_FALSE(sum.overflowed);
    EXPECT_LT(MaxDeviation(log, "h3_true_cm", 20.0, 1100), 5e-3);
    EXPECT_EQ(At(log, "cv1_fault", 200), ValveFaultCode(f));
  }
}

TEST(ClosedLoop, StuckAtMinimumDrainsTanksOneAndTwoToH3) {
  Scenario s = Base(1500);
  s.events = {Fault(150, ValveFault::kStuckAtMinimum), Reconfigure(160)};
  const Log log = RunScenario(s);
  EXPECT_EQ(At(log, "cv1_pos_pct", 150), 0.0);
  EXPECT_LT(At(log, "h1_true_cm", 300), At(log, "h1_true_cm", 150) - 1.0);
  EXPECT_NEAR(At(log, "h1_true_cm", 1500), 20.0, 2e-3);
  EXPECT_NEAR(At(log, "h2_true_cm", 1500), 20.0, 2e-3);
}

TEST(ClosedLoop, StuckAtLastPositionHoldsTheValveWhileU1Moves) {
  Scenario s = Base(400);
  s.control.set_points = {{0.0, 20.0}, {100.0, 22.0}};
  s.events = {Fault(150, ValveFault::kStuckAtLastPosition)};
  const Log log = RunScenario(s);
  const double frozen = At(log, "cv1_pos_pct", 150);
  EXPECT_EQ(frozen, At(log, "u1_cmd_pct", 149));  // no lag: where the last command put it
  EXPECT_EQ(MaxDeviation(log, "cv1_pos_pct", frozen, 150), 0.0);
  EXPECT_GT(MaxDeviation(log, "u1_cmd_pct", frozen, 150), 1.0);  // while the command moves
  // The observers still see the controller's command.
  EXPECT_EQ(At(log, "u1_pct", 300), At(log, "u1_cmd_pct", 300));
}

TEST(ClosedLoop, ControllerFailureHidesU1AndClosesCv1) {
  Scenario s = Base(400);
  s.events = {Fault(150, ValveFault::kControllerFailure)};
  const Log log = RunScenario(s);
  EXPECT_GT(At(log, "u1_pct", 149), 0.0);
  EXPECT_NEAR(At(log, "u1_loop_ma", 149), 4 + 16 * At(log, "u1_cmd_pct", 149) / 100, 1e-12);
  EXPECT_EQ(MaxDeviation(log, "u1_pct", 0.0, 150), 0.0);
  EXPECT_EQ(MaxDeviation(log, "u1_loop_ma", 0.0, 150), 0.0);
  EXPECT_EQ(MaxDeviation(log, "cv1_pos_pct", 0.0, 151), 0.0);
  // The controller, unaware, opens its command as h3 falls.
  EXPECT_GT(At(log, "u1_cmd_pct", 400), At(log, "u1_cmd_pct", 149));
  EXPECT_LT(At(log, "h3_true_cm", 400), 19.0);
}

TEST(ClosedLoop, SameSeedSameTraceOtherSeedOtherNoise) {
  Scenario s = Base(300);
  for (auto& sensor : s.sim.sensors) sensor.noise_std_cm = 0.05;
  s.events = {Fault(150, ValveFault::kStuckAtMaximum), Reconfigure(160)};
  const Log a = RunScenario(s), b = RunScenario(s);
  EXPECT_EQ(FormatLogCsv(a), FormatLogCsv(b));
  s.sim.seed = 99;
  const Log c = RunScenario(s);
  EXPECT_NE(a.Column("h3_cm"), c.Column("h3_cm"));
  EXPECT_EQ(a.Column("t_s"), c.Column("t_s"));
}

}  // namespace
}  // namespace anfis::plant
