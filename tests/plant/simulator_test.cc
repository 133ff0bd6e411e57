// The simulated rig: volume balance, steady states against the solver, RK4's order, flow
// reversal, every CV1 fault's physical effect, the interlock, and the level sensors.
#include "anfis/plant/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::plant {
namespace {

PlantParameters Default() { return LoadPlantParameters(kDefaultPlantFile); }

// Outflow of tank 3 through V3 at level h (cm^3/s), written out from Table 1's orifice law.
double Q3(const PlantParameters& p, double h_cm) {
  return p.beta3 * p.a3_cm2 * std::sqrt(2 * p.gravity_cm_s2 * h_cm);
}

// The level at which V3 carries q (cm).
double LevelForQ3(const PlantParameters& p, double q_cm3_s) {
  const double v = q_cm3_s / (p.beta3 * p.a3_cm2);
  return v * v / (2 * p.gravity_cm_s2);
}

double Balance(const Simulator& sim, double v0) {
  const VolumeLedger& l = sim.ledger();
  return (sim.StoredVolume() - v0) - (l.inflow_cm3 - l.outflow_cm3 - l.spill_cm3 + l.dry_clamp_cm3);
}

TEST(VolumeBalance, HoursWithOverflowDrainsAndInflowSteps) {
  const PlantParameters p = Default();
  SimulatorOptions o;
  o.cv1.lag_time_constant_s = 4.0;
  o.cv2.lag_time_constant_s = 2.0;
  Simulator sim(p, o, {5, 3, 1}, 0, 0);
  const double v0 = sim.StoredVolume();
  auto run = [&](int seconds, double u1, double u2) {
    for (int k = 0; k < seconds; ++k) sim.Step(u1, u2);
  };
  run(1800, 100, 100);  // fills every tank to the top and spills
  const double spill_after_fill = sim.ledger().spill_cm3;
  run(600, 100, 100);
  // Steady overflow: everything that enters and does not leave through V3 spills over.
  const double spill_rate = (sim.ledger().spill_cm3 - spill_after_fill) / 600;
  EXPECT_NEAR(spill_rate, 100 * (p.k1_cm3_per_pct_s + p.k2_cm3_per_pct_s) - Q3(p, 60.0), 0.5);
  sim.SetDrain(0, true);
  sim.SetDrain(1, true);
  sim.SetDrain(2, true);
  run(1800, 30, 20);
  sim.SetDrain(1, false);
  sim.SetExtraInflow(1, 40);
  run(1800, 0, 0);
  sim.SetExtraInflow(1, 0);
  run(3600, 0, 0);  // drains everything close to empty
  sim.SetDrain(0, false);
  sim.SetDrain(2, false);
  run(1800, 60, 5);
  EXPECT_DOUBLE_EQ(sim.time_s(), 11400.0);

  const VolumeLedger& l = sim.ledger();
  EXPECT_GT(l.spill_cm3, 1e5);
  EXPECT_GT(l.spill_per_tank_cm3[0], 0);
  EXPECT_NEAR(l.spill_per_tank_cm3[0] + l.spill_per_tank_cm3[1] + l.spill_per_tank_cm3[2],
              l.spill_cm3, 1e-9 * l.spill_cm3);
  EXPECT_GT(l.outflow_cm3, 1e5);
  EXPECT_LT(std::fabs(Balance(sim, v0)), 1e-9 * l.inflow_cm3);
}

TEST(VolumeBalance, DryClampIsBookedWhenAStiffDrainOvershoots) {
  // One coarse RK4 step per 20 s sample lets a draining tank undershoot zero; the clamp adds
  // that volume back, and the ledger must say so.
  const PlantParameters p = Default();
  SimulatorOptions o;
  o.sample_time_s = 20;
  o.substeps = 1;
  Simulator sim(p, o, {0.5, 0.2, 0.3}, 0, 0);
  sim.SetDrain(0, true);
  sim.SetDrain(1, true);
  sim.SetDrain(2, true);
  const double v0 = sim.StoredVolume();
  for (int k = 0; k < 50; ++k) sim.Step(0, 0);
  EXPECT_GT(sim.ledger().dry_clamp_cm3, 0);
  for (double h : sim.levels()) EXPECT_GE(h, 0);
  EXPECT_LT(std::fabs(Balance(sim, v0)), 1e-9 * (sim.ledger().outflow_cm3 + v0));
}

TEST(SteadyState, SimulatorSettlesOnTheSolversLevels) {
  const PlantParameters p = Default();
  const OperatingPoint targets[] = {SolveOperatingPointForH3(p, 20.0, 10.0),
                                    SolveSteadyState(p, 50.0, 20.0)};
  for (const OperatingPoint& op : targets) {
    Simulator sim(p, SimulatorOptions{}, {2, 1, 0.5}, 0, 0);
    for (int k = 0; k < 40000; ++k) sim.Step(op.u1_pct, op.u2_pct);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(sim.levels()[i], op.h[i], 1e-6) << "tank " << i;
    // At rest the ledger's last sample carries exactly the outflow through V3.
    const Sample s = sim.Step(op.u1_pct, op.u2_pct);
    EXPECT_NEAR(s.flows.q3, Q3(p, op.h[2]), 1e-6);
    EXPECT_NEAR(s.flows.q3, p.k1_cm3_per_pct_s * op.u1_pct + p.k2_cm3_per_pct_s * op.u2_pct, 1e-6);
  }
}

// Levels 200 s into a filling transient that stays far from equal levels (where the square
// root is not smooth), with `substeps` RK4 steps per 20 s sample.
Levels Transient(int substeps) {
  SimulatorOptions o;
  o.sample_time_s = 20;
  o.substeps = substeps;
  Simulator sim(Default(), o, {20, 10, 2}, 60, 0);
  for (int k = 0; k < 10; ++k) sim.Step(60, 0);
  return sim.levels();
}

TEST(Rk4, HalvingTheStepShrinksTheErrorSixteenfold) {
  const Levels ref = Transient(1024);
  auto error = [&](int substeps) {
    const Levels h = Transient(substeps);
    double e = 0;
    for (int i = 0; i < 3; ++i) e = std::max(e, std::fabs(h[i] - ref[i]));
    return e;
  };
  const double e1 = error(1), e2 = error(2), e4 = error(4);
  EXPECT_GT(e1, 1e-8);  // the coarse error is well above rounding
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
  EXPECT_GT(e2 / e4, 12.0);
  EXPECT_LT(e2 / e4, 20.0);
}

TEST(Flows, ReverseWhenTankTwoIsHigher) {
  const PlantParameters p = Default();
  Simulator sim(p, SimulatorOptions{}, {10, 40, 5}, 0, 0);
  const Sample s = sim.Step(0, 0);
  EXPECT_LT(s.flows.q12, 0);
  const double dh = s.h[1] - s.h[0];
  EXPECT_NEAR(s.flows.q12, -p.beta12 * p.a12_cm2 * std::sqrt(2 * p.gravity_cm_s2 * dh), 1e-9);
  EXPECT_GT(s.h[0], 10.0);  // tank 1 fills from tank 2
  EXPECT_LT(s.h[1], 40.0);
  // Tanks 1 and 2 only exchange water with each other: what tank 1 gained, tank 2 lost plus
  // what tank 2 passed on to tank 3 (which is higher than zero but lower than tank 2).
  EXPECT_NEAR(p.tank_area_cm2[0] * (s.h[0] - 10.0) + p.tank_area_cm2[1] * (s.h[1] - 40.0) +
                  p.tank_area_cm2[2] * (s.h[2] - 5.0),
              -sim.ledger().outflow_cm3, 1e-9);
  // Over one second the level change is close to the mean of the initial and final rates.
  const double q12_0 = -p.beta12 * p.a12_cm2 * std::sqrt(2 * p.gravity_cm_s2 * 30.0);
  EXPECT_NEAR(s.h[0] - 10.0, -0.5 * (q12_0 + s.flows.q12) / p.tank_area_cm2[0], 1e-4);
}

TEST(Valves, CommandsAreClampedAndTheLoopCurrentScales) {
  Simulator sim(Default(), SimulatorOptions{}, {20, 15, 10}, 50, 50);
  Sample s = sim.Step(150, -20);
  EXPECT_EQ(s.cv1_position_pct, 100);
  EXPECT_EQ(s.cv2_position_pct, 0);
  EXPECT_EQ(s.u1_seen_pct, 100);
  EXPECT_DOUBLE_EQ(s.u1_loop_ma, 20.0);
  s = sim.Step(50, 0);
  EXPECT_DOUBLE_EQ(s.u1_loop_ma, 12.0);
  s = sim.Step(0, 0);
  EXPECT_DOUBLE_EQ(s.u1_loop_ma, 4.0);
}

TEST(Valves, FirstOrderLagFollowsTheExponential) {
  SimulatorOptions o;
  o.cv1.lag_time_constant_s = 8.0;
  Simulator sim(Default(), o, {20, 15, 10}, 10, 0);
  for (int k = 1; k <= 20; ++k) {
    const Sample s = sim.Step(90, 0);
    EXPECT_NEAR(s.cv1_position_pct, 90 - 80 * std::exp(-k / 8.0), 1e-9);
  }
}

TEST(ValveFaults, StuckAtMinimumEmptiesTankOneTowardsTheOthers) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveOperatingPointForH3(p, 20.0, 10.0);
  Simulator sim(p, SimulatorOptions{}, op.h, op.u1_pct, op.u2_pct);
  sim.InjectValveFault(ValveFault::kStuckAtMinimum);
  Sample s = sim.Step(op.u1_pct, 10);
  EXPECT_EQ(s.cv1_position_pct, 0);
  EXPECT_EQ(s.flows.inflow[0], 0);
  EXPECT_EQ(s.u1_seen_pct, op.u1_pct);  // the observers still see the controller's u1
  EXPECT_LT(s.h[0], op.h[0]);
  for (int k = 0; k < 30000; ++k) s = sim.Step(100, 10);  // the command no longer matters
  // With only CV2 feeding tank 3 the three levels meet where V3 carries k2 * 10 %.
  const double h_end = LevelForQ3(p, p.k2_cm3_per_pct_s * 10);
  EXPECT_NEAR(h_end, 0.6975, 1e-3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.h[i], h_end, 2e-3) << "tank " << i;
}

TEST(ValveFaults, StuckAtMaximumOverflowsTankOneUnlessTheInterlockIsolatesCv1) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveOperatingPointForH3(p, 20.0, 10.0);
  Simulator sim(p, SimulatorOptions{}, op.h, op.u1_pct, op.u2_pct);
  Simulator isolated = sim;
  sim.InjectValveFault(ValveFault::kStuckAtMaximum);
  isolated.InjectValveFault(ValveFault::kStuckAtMaximum);
  isolated.SetInterlock(true);
  // The first second: tank 1 gains about (k1 * 100 - q12) / A1.
  Sample s = sim.Step(0, 10);
  EXPECT_EQ(s.cv1_position_pct, 100);
  const double q12 = p.beta12 * p.a12_cm2 * std::sqrt(2 * p.gravity_cm_s2 * (op.h[0] - op.h[1]));
  EXPECT_NEAR(s.h[0] - op.h[0], (100 * p.k1_cm3_per_pct_s - q12) / p.tank_area_cm2[0], 5e-3);
  // Even with 0 % commanded the inflow (136 + 13.6 cm^3/s) exceeds what V3 can pass at the top
  // (126 cm^3/s), so the level the chain would need lies above the tanks: they spill.
  EXPECT_GT(LevelForQ3(p, 100 * p.k1_cm3_per_pct_s + 10 * p.k2_cm3_per_pct_s), 60.0);
  double first_spill_s = -1;
  for (int k = 0; k < 4000; ++k) {
    s = sim.Step(0, 10);
    if (first_spill_s < 0 && sim.ledger().spill_cm3 > 0) first_spill_s = s.t_s;
  }
  EXPECT_GT(first_spill_s, 0);
  EXPECT_EQ(s.h[0], p.tank_height_cm);
  EXPECT_GT(sim.ledger().spill_per_tank_cm3[0], 1e4);

  Sample si;
  for (int k = 0; k < 4001; ++k) si = isolated.Step(0, 10);
  EXPECT_EQ(si.cv1_position_pct, 100);  // still stuck open, but the pump is off
  EXPECT_FALSE(si.pump1_on);
  EXPECT_EQ(si.flows.inflow[0], 0);
  EXPECT_EQ(isolated.ledger().spill_cm3, 0);
  EXPECT_LT(si.h[0], op.h[0]);
}

TEST(ValveFaults, StuckAtLastPositionHoldsWhileTheCommandMoves) {
  const PlantParameters p = Default();
  SimulatorOptions o;
  o.cv1.lag_time_constant_s = 5.0;
  Simulator sim(p, o, {20, 15, 10}, 20, 10);
  for (int k = 0; k < 3; ++k) sim.Step(60, 10);  // the valve is on its way to 60 %
  const double frozen = sim.cv1_position_pct();
  EXPECT_NEAR(frozen, 60 - 40 * std::exp(-3 / 5.0), 1e-9);
  sim.InjectValveFault(ValveFault::kStuckAtLastPosition);
  for (double u : {0.0, 100.0, 35.0, 80.0}) {
    const Sample s = sim.Step(u, 10);
    EXPECT_EQ(s.cv1_position_pct, frozen);
    EXPECT_EQ(s.u1_seen_pct, u);
    EXPECT_NEAR(s.flows.inflow[0], p.k1_cm3_per_pct_s * frozen, 1e-12);
  }
  sim.InjectValveFault(ValveFault::kNone);  // repaired: it follows the command again
  const Sample s = sim.Step(100, 10);
  EXPECT_NEAR(s.cv1_position_pct, 100 - (100 - frozen) * std::exp(-1 / 5.0), 1e-9);
}

TEST(ValveFaults, ControllerFailureLosesTheSignal) {
  const PlantParameters p = Default();
  SimulatorOptions o;
  o.cv1.lag_time_constant_s = 3.0;
  Simulator sim(p, o, {30, 25, 20}, 50, 10);
  sim.InjectValveFault(ValveFault::kControllerFailure);
  Sample s;
  for (int k = 1; k <= 30; ++k) {
    s = sim.Step(70, 10);
    EXPECT_EQ(s.u1_seen_pct, 0);
    EXPECT_EQ(s.u1_loop_ma, 0);
    EXPECT_EQ(s.u1_cmd_pct, 70);
    // The actuator still works: it closes along its own lag.
    EXPECT_NEAR(s.cv1_position_pct, 50 * std::exp(-k / 3.0), 1e-9);
  }
  EXPECT_LT(s.cv1_position_pct, 0.01);
  EXPECT_EQ(sim.U1Seen(70), 0);
  EXPECT_EQ(sim.U1LoopCurrentMa(70), 0);

  Simulator no_lag(p, SimulatorOptions{}, {30, 25, 20}, 50, 10);
  no_lag.InjectValveFault(ValveFault::kControllerFailure);
  s = no_lag.Step(70, 10);
  EXPECT_EQ(s.cv1_position_pct, 0);
  EXPECT_EQ(s.flows.inflow[0], 0);
}

TEST(Interlock, PumpOffStopsTheFlowThroughCv1) {
  const PlantParameters p = Default();
  Simulator sim(p, SimulatorOptions{}, {30, 25, 20}, 80, 0);
  sim.SetInterlock(true);
  const Sample s = sim.Step(80, 0);
  EXPECT_FALSE(s.pump1_on);
  EXPECT_EQ(s.cv1_position_pct, 80);
  EXPECT_EQ(s.flows.inflow[0], 0);
  EXPECT_EQ(sim.ledger().inflow_cm3, 0);  // nothing at all entered
  EXPECT_LT(s.h[0], 30);
  sim.SetInterlock(false);
  EXPECT_NEAR(sim.Step(80, 0).flows.inflow[0], 80 * p.k1_cm3_per_pct_s, 1e-12);
}

TEST(Disturbances, DrainAndInflowStepAddTheirFlows) {
  const PlantParameters p = Default();
  Simulator sim(p, SimulatorOptions{}, {30, 25, 20}, 0, 0);
  sim.SetDrain(1, true);
  sim.SetExtraInflow(2, 25);
  const Sample s = sim.Step(0, 0);
  EXPECT_NEAR(s.flows.drain[1],
              p.drain_ratio[1] * p.drain_area_cm2[1] * std::sqrt(2 * p.gravity_cm_s2 * s.h[1]),
              1e-12);
  EXPECT_EQ(s.flows.drain[0], 0);
  EXPECT_EQ(s.flows.inflow[2], 25);
  EXPECT_NEAR(sim.ledger().inflow_cm3, 25.0, 1e-12);
  EXPECT_THROW(sim.SetDrain(3, true), Error);
  EXPECT_THROW(sim.SetExtraInflow(0, -1), Error);
}

TEST(Sensors, NoiseHasTheRequestedMeanAndStandardDeviation) {
  SimulatorOptions o;
  o.sensors[0].noise_std_cm = 0.5;
  o.sensors[0].bias_cm = 0.2;
  o.sensors[2].noise_std_cm = 0.1;
  o.seed = 42;
  Simulator sim(Default(), o, {30, 25, 20}, 0, 0);
  const int n = 40000;
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, cross = 0;
  for (int k = 0; k < n; ++k) {
    const Levels y = sim.Measure();
    for (int i = 0; i < 3; ++i) {
      sum[i] += y[i];
      sum2[i] += y[i] * y[i];
    }
    cross += (y[0] - 30.2) * (y[2] - 20.0);
  }
  auto mean = [&](int i) { return sum[i] / n; };
  auto stdev = [&](int i) { return std::sqrt(sum2[i] / n - mean(i) * mean(i)); };
  EXPECT_NEAR(mean(0), 30.2, 4 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(stdev(0), 0.5, 0.5 * 0.02);
  EXPECT_EQ(stdev(1), 0);  // noise-free sensor reads the level exactly
  EXPECT_EQ(mean(1), 25);
  EXPECT_NEAR(mean(2), 20.0, 4 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(stdev(2), 0.1, 0.1 * 0.02);
  // The streams are independent: correlation coefficient near 0.
  EXPECT_LT(std::fabs(cross / n / (0.5 * 0.1)), 0.03);
}

TEST(Sensors, QuantisationRoundsToTheAdcStepAndClampsToTheSpan) {
  SimulatorOptions o;
  for (auto& s : o.sensors) s.quantize = true;
  o.sensors[1].bias_cm = 5.0;   // reads above the 60 cm span
  o.sensors[2].bias_cm = -3.0;  // reads below 0
  Simulator sim(Default(), o, {20.01, 58, 1}, 0, 0);
  const Levels y = sim.Measure();
  const double step = 60.0 / 4095.0;  // 12 bits over 4-20 mA = 0..60 cm
  const double counts = y[0] / step;
  EXPECT_NEAR(counts, std::round(counts), 1e-9);
  EXPECT_LE(std::fabs(y[0] - 20.01), step / 2 + 1e-12);
  EXPECT_NEAR(y[0], 1366 * step, 1e-12);  // 20.01 cm * 4095 / 60 = 1365.68 counts
  EXPECT_EQ(y[1], 60.0);
  EXPECT_EQ(y[2], 0.0);

  // Sweeping the level shows the staircase: readings change in whole steps.
  SimulatorOptions o8;
  o8.sensors[0].quantize = true;
  o8.sensors[0].adc_bits = 8;
  const double step8 = 60.0 / 255.0;
  for (double h = 10.0; h < 11.0; h += 0.01) {
    Simulator s8(Default(), o8, {h, 0, 0}, 0, 0);
    const double r = s8.Measure()[0];
    EXPECT_LE(std::fabs(r - h), step8 / 2 + 1e-12);
    EXPECT_NEAR(r / step8, std::round(r / step8), 1e-9);
  }
}

TEST(Sensors, BiasFaultShiftsAndStuckFaultHolds) {
  const PlantParameters p = Default();
  Simulator sim(p, SimulatorOptions{}, {30, 25, 20}, 0, 0);
  sim.Step(0, 0);
  const Levels before = sim.Measure();
  sim.InjectSensorFault(0, SensorFault::kBias, 2.5);
  sim.InjectSensorFault(2, SensorFault::kStuck);
  Sample s;
  for (int k = 0; k < 50; ++k) s = sim.Step(0, 0);
  EXPECT_DOUBLE_EQ(s.y[0], s.h[0] + 2.5);
  EXPECT_EQ(s.y[1], s.h[1]);
  EXPECT_EQ(s.y[2], before[2]);  // held while the level has fallen
  EXPECT_GT(std::fabs(s.h[2] - before[2]), 0.5);
  sim.InjectSensorFault(2, SensorFault::kNone);
  EXPECT_EQ(sim.Measure()[2], s.h[2]);
}

TEST(Sensors, DriftFaultGrowsLinearlyFromZeroAtTheFaultInstant) {
  const PlantParameters p = Default();
  SimulatorOptions o;
  o.sample_time_s = 0.5;
  Simulator sim(p, o, {30, 25, 20}, 0, 0);
  for (int k = 0; k < 7; ++k) sim.Step(20, 10);
  const double t0 = sim.time_s();           // 3.5 s
  const double rate = 0.01, fall = -0.004;  // cm/s, either sign
  sim.InjectSensorFault(0, SensorFault::kDrift, rate);
  sim.InjectSensorFault(2, SensorFault::kDrift, fall);
  const Levels at_fault = sim.Measure();  // no offset yet at the fault instant
  EXPECT_EQ(at_fault[0], sim.levels()[0]);
  EXPECT_EQ(at_fault[2], sim.levels()[2]);
  for (int k = 0; k < 120; ++k) {
    const Sample s = sim.Step(20, 10);
    EXPECT_EQ(s.y[0], s.h[0] + rate * (s.t_s - t0)) << "t = " << s.t_s;
    EXPECT_EQ(s.y[1], s.h[1]);
    EXPECT_EQ(s.y[2], s.h[2] + fall * (s.t_s - t0)) << "t = " << s.t_s;
  }
  EXPECT_NEAR(sim.Measure()[0] - sim.levels()[0], rate * 60.0, 1e-12);  // 120 samples of 0.5 s
  // A new drift restarts from 0 at its own instant; kNone clears it.
  const double t1 = sim.time_s();
  sim.InjectSensorFault(0, SensorFault::kDrift, -rate);
  Sample s;
  for (int k = 0; k < 10; ++k) s = sim.Step(20, 10);
  EXPECT_EQ(s.y[0], s.h[0] - rate * (s.t_s - t1));
  sim.InjectSensorFault(0, SensorFault::kNone);
  EXPECT_EQ(sim.Measure()[0], sim.levels()[0]);
  EXPECT_THROW(sim.InjectSensorFault(1, SensorFault::kDrift, std::nan("")), Error);
}

TEST(Sensors, DriftOverHoursIsCountedInSamplesNotSummed) {
  // 0.1 s is not a binary fraction: summing it 36000 times would drift by many ulps; the offset
  // is rate * (k Ts) from the sample count instead.
  SimulatorOptions o;
  o.sample_time_s = 0.1;
  o.substeps = 1;
  Simulator sim(Default(), o, {30, 25, 20}, 0, 0);
  sim.InjectSensorFault(1, SensorFault::kDrift, 0.002);
  Sample s;
  for (int k = 0; k < 36000; ++k) s = sim.Step(30, 10);
  EXPECT_EQ(s.t_s, 36000 * 0.1);
  EXPECT_EQ(s.y[1], s.h[1] + 0.002 * (36000 * 0.1));
}

std::vector<double> Readings(std::uint64_t seed) {
  SimulatorOptions o;
  o.seed = seed;
  for (auto& s : o.sensors) s.noise_std_cm = 0.3;
  Simulator sim(Default(), o, {30, 25, 20}, 40, 10);
  std::vector<double> out;
  for (int k = 0; k < 200; ++k) {
    const Sample s = sim.Step(40, 10);
    out.insert(out.end(), s.y.begin(), s.y.end());
  }
  return out;
}

TEST(Sensors, SameSeedSameReadingsOtherSeedOtherNoise) {
  const std::vector<double> a = Readings(7), b = Readings(7), c = Readings(8);
  EXPECT_EQ(a, b);  // bit-identical
  int same = 0;
  for (size_t i = 0; i < a.size(); ++i) same += a[i] == c[i];
  EXPECT_EQ(same, 0);
  // And the three sensors of one run do not share a stream.
  EXPECT_NE(a[0] - 30, a[1] - 25);
}

TEST(Simulator, RejectsInvalidSetUp) {
  const PlantParameters p = Default();
  SimulatorOptions o;
  o.substeps = 0;
  EXPECT_THROW(Simulator(p, o, {1, 1, 1}, 0, 0), Error);
  o = SimulatorOptions{};
  o.sample_time_s = -1;
  EXPECT_THROW(Simulator(p, o, {1, 1, 1}, 0, 0), Error);
  o = SimulatorOptions{};
  o.sensors[1].adc_bits = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("adc_bits"), std::string::npos);
  EXPECT_THROW(Simulator(p, SimulatorOptions{}, {61, 1, 1}, 0, 0), Error);
  EXPECT_THROW(Simulator(p, SimulatorOptions{}, {1, 1, 1}, 101, 0), Error);
  Simulator sim(p, SimulatorOptions{}, {1, 1, 1}, 0, 0);
  EXPECT_THROW(sim.Step(std::nan(""), 0), Error);
  EXPECT_THROW(sim.InjectSensorFault(-1, SensorFault::kBias, 1), Error);
}

TEST(ValveFaultNames, RoundTrip) {
  for (ValveFault f : {ValveFault::kNone, ValveFault::kStuckAtMinimum, ValveFault::kStuckAtMaximum,
                       ValveFault::kStuckAtLastPosition, ValveFault::kControllerFailure}) {
    EXPECT_EQ(ParseValveFault(ValveFaultName(f)), f);
  }
  EXPECT_THROW(ParseValveFault("stuck"), Error);
  for (SensorFault f :
       {SensorFault::kNone, SensorFault::kBias, SensorFault::kStuck, SensorFault::kDrift}) {
    EXPECT_EQ(ParseSensorFault(SensorFaultName(f)), f);
  }
  EXPECT_STREQ(SensorFaultName(SensorFault::kDrift), "drift");
  EXPECT_THROW(ParseSensorFault("ramp"), Error);
}

}  // namespace
}  // namespace anfis::plant
