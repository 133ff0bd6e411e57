// The disturbance limit of identification (validation/identification_bound.h): the largest tank-1
// disturbance, the separation of a departure from every bounded flow step, and the bound of the
// paper's scenarios and of campaign runs.
#include "anfis/validation/identification_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/plant/scenario.h"
#include "anfis/validation/host_fdi.h"
#include "support/expect_error.h"

namespace anfis::validation {
namespace {

TEST(IdentificationBoundTest, TheLargestDisturbanceIsTheDrainAtTheLevelOrTheInflow) {
  const plant::PlantParameters p;  // drain 0.1 x 1.2272 cm^2, A1 615.75 cm^2
  const double drain_23 = 0.1 * 1.2272 * std::sqrt(2 * 981.0 * 23.0);  // 26.1 cm^3/s
  EXPECT_NEAR(LargestTank1DisturbanceCm(p, 23, 0, 1), drain_23 / 615.7522, 1e-12);
  EXPECT_NEAR(LargestTank1DisturbanceCm(p, 23, 15, 2), 2 * drain_23 / 615.7522, 1e-12);
  EXPECT_NEAR(LargestTank1DisturbanceCm(p, 23, 40, 1), 40 / 615.7522, 1e-12);
  EXPECT_EQ(LargestTank1DisturbanceCm(p, -1, 0, 1), 0);  // an empty tank drains nothing
}

TEST(IdentificationBoundTest, ARampIsSeparatedOnceItsExcessOverTheBoundOutgrowsTheNoise) {
  const double z = 5.2, sigma = 0.05;
  std::vector<double> ramp;
  for (int m = 1; m <= 20; ++m) ramp.push_back(0.1 * m);
  // (0.1 - 0.05)^2 sum m^2 >= (5.2 x 0.05)^2: sum m^2 >= 27.04, reached at n = 4 (30; 14 at 3).
  EXPECT_EQ(DisturbanceSeparatedSamples(ramp, sigma, 0.05, z), 4);
  // Without a disturbance to tell it from (d_max = 0): 0.01 sum m^2 >= 0.0676 at n = 3.
  EXPECT_EQ(DisturbanceSeparatedSamples(ramp, sigma, 0, z), 3);
  // A ramp a drain could make is never told from it.
  EXPECT_EQ(DisturbanceSeparatedSamples(ramp, sigma, 0.1, z), -1);
  EXPECT_EQ(DisturbanceSeparatedSamples(ramp, sigma, 0.2, z), -1);
}

TEST(IdentificationBoundTest, AGrowingDepartureIsToldFromAConstantStepByItsShape) {
  // A frozen valve while the loop moves the command: the flow deficit grows, P(m) = c m^2. Its
  // mean slope over the first samples is below d_max, yet no constant step fits it for long.
  std::vector<double> curve;
  for (int m = 1; m <= 60; ++m) curve.push_back(0.001 * m * m);
  const long long n = DisturbanceSeparatedSamples(curve, 0.05, 0.1, 5.2);
  EXPECT_GT(n, 10);
  EXPECT_LT(n, 60);
  // Its excess over a bound of the size of its own early slope takes longer to show.
  EXPECT_GT(DisturbanceSeparatedSamples(curve, 0.05, 0.0, 5.2), 0);
  EXPECT_LT(DisturbanceSeparatedSamples(curve, 0.05, 0.0, 5.2), n);
}

TEST(IdentificationBoundTest, RefusesANonPositiveNoise) {
  test::ExpectError([] { DisturbanceSeparatedSamples({1.0}, 0, 0.05, 5.2); },
                    "identification bound", "sigma > 0");
  test::ExpectError([] { DisturbanceSeparatedSamples({1.0}, 0.05, -1, 5.2); },
                    "identification bound", "d_max >= 0");
}

// The paper's scenarios: a valve stuck at an end is told from any drain within seconds, a
// valve frozen at its last position only once the loop has moved the command far enough, and a
// controller failure by its loop current at once.
TEST(IdentificationBoundTest, ThePaperScenariosBounds) {
  const FdiConfig config = LoadFdiConfig("models/fdi.json");
  const HostFdiFactory factory(FdiObserverSet::Load("models/observers", config.sample_time_s,
                                                    config.band_min_cm, config.band_max_cm),
                               config);
  FdiRunOptions o;
  double bound[4] = {};
  int k = 0;
  for (const char* name :
       {"stuck-at-minimum", "stuck-at-maximum", "stuck-at-last-position", "controller-failure"}) {
    const plant::Scenario s =
        plant::LoadScenario(std::string("models/scenarios/fdi/fdi-") + name + ".json");
    auto fdi = factory.Make(true);
    EXPECT_EQ(FirstValveFaultOnset(s), 150) << name;
    ValveFaultRecorder recorder(FirstValveFaultOnset(s), s.sim.sample_time_s);
    RunFdiScenario(s, fdi.get(), o, nullptr, &recorder);
    // Commands from the start, L1 readings from the onset, both up to the first alarm.
    EXPECT_EQ(recorder.commands().size(), 150 + recorder.l1_readings().size()) << name;
    bound[k++] = ScenarioIdentificationBound(s, recorder, 0);
    // A scenario without a valve fault has no bound.
    EXPECT_EQ(FirstValveFaultOnset(WithoutFaults(s)), -1) << name;
    EXPECT_EQ(ScenarioIdentificationBound(WithoutFaults(s), recorder, 0), -1) << name;
  }
  EXPECT_GE(bound[0], 2);
  EXPECT_LE(bound[0], 8);
  EXPECT_GE(bound[1], 2);
  EXPECT_LE(bound[1], 8);
  EXPECT_GT(bound[2], 3 * bound[1]);
  EXPECT_LE(bound[2], 60);
  EXPECT_EQ(bound[3], 1);
}

}  // namespace
}  // namespace anfis::validation
