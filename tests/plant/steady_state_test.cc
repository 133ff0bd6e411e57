// Steady states of eq. (1) from the solver, checked against the closed-form chain solution and
// against the paper's Table 2 and results scenario.
#include <gtest/gtest.h>

#include <cmath>

#include "anfis/core/util/error.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::plant {
namespace {

PlantParameters Default() { return LoadPlantParameters(kDefaultPlantFile); }

void ExpectStationary(const PlantParameters& p, const OperatingPoint& op, const PlantInput& extra) {
  PlantInput in = extra;
  in.cv1_flow_cm3_s = p.k1_cm3_per_pct_s * op.u1_pct;
  in.cv2_flow_cm3_s = p.k2_cm3_per_pct_s * op.u2_pct;
  const Levels r = LevelRates(p, op.h, in);
  for (double v : r) EXPECT_LT(std::fabs(v), 1e-12);
}

TEST(SteadyState, Table2LevelsAtEightyPercentWithoutCv2) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveSteadyState(p, 80.0, 0.0);
  ExpectStationary(p, op, {});
  // Table 2 (55.66, 50.7, 44.45) within 0.25 cm: k1 = 1.362 was chosen from its flows.
  EXPECT_NEAR(op.h[0], 55.66, 0.25);
  EXPECT_NEAR(op.h[1], 50.70, 0.25);
  EXPECT_NEAR(op.h[2], 44.45, 0.25);
  // Independent check: the outflow of tank 3 carries the whole inflow.
  const double q3 = p.beta3 * p.a3_cm2 * std::sqrt(2 * p.gravity_cm_s2 * op.h[2]);
  EXPECT_NEAR(q3, p.k1_cm3_per_pct_s * 80.0, 1e-9);
}

TEST(SteadyState, PaperResultsScenarioIsInterior) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveOperatingPointForH3(p, 20.0, 10.0);
  ExpectStationary(p, op, {});
  EXPECT_NEAR(op.u1_pct, 43.6, 0.1);
  EXPECT_NEAR(op.h[1], 21.9, 0.1);
  EXPECT_NEAR(op.h[0], 23.3, 0.1);
  const OperatingPoint back = SolveSteadyState(p, op.u1_pct, 10.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.h[i], op.h[i], 1e-9);
}

TEST(SteadyState, ReconfiguredLoopOnU2AloneLevelsEqual) {
  const PlantParameters p = Default();
  const OperatingPoint op = SolveOperatingPointForH3WithU2(p, 20.0, 0.0);
  ExpectStationary(p, op, {});
  EXPECT_NEAR(op.h[0], 20.0, 1e-6);  // no flow through tanks 1 and 2: levels equalise
  EXPECT_NEAR(op.h[1], 20.0, 1e-6);
  const double q3 = p.beta3 * p.a3_cm2 * std::sqrt(2 * p.gravity_cm_s2 * 20.0);
  EXPECT_NEAR(op.u2_pct, q3 / p.k2_cm3_per_pct_s, 1e-9);
}

TEST(SteadyState, WithOpenDrainLowerLevels) {
  const PlantParameters p = Default();
  PlantInput drain;
  drain.drain_open = {false, true, false};
  const OperatingPoint with = SolveSteadyState(p, 60.0, 10.0, drain);
  const OperatingPoint without = SolveSteadyState(p, 60.0, 10.0);
  ExpectStationary(p, with, drain);
  for (int i = 0; i < 3; ++i) EXPECT_LT(with.h[i], without.h[i]);
}

TEST(SteadyState, OverflowingSteadyStateIsAnError) {
  const PlantParameters p = Default();
  EXPECT_THROW(SolveSteadyState(p, 100.0, 100.0), Error);
  EXPECT_THROW(SolveOperatingPointForH3(p, 59.0, 100.0), Error);  // needs u1 < 0
}

}  // namespace
}  // namespace anfis::plant
