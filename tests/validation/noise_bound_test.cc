// The noise limit of detection (validation/noise_bound.h): the one-sided quantile, the reading's
// sigma, the first crossing of the signature, and the bound in campaign runs.
#include "anfis/validation/noise_bound.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/plant/scenario.h"
#include "anfis/validation/campaign_run.h"
#include "anfis/validation/campaign_spec.h"
#include "anfis/validation/host_fdi.h"
#include "support/expect_error.h"

namespace anfis::validation {
namespace {

TEST(NoiseBoundTest, OneSidedQuantileMatchesTheNormalTable) {
  EXPECT_NEAR(OneSidedQuantile(0.025), 1.959963984540054, 1e-12);
  EXPECT_NEAR(OneSidedQuantile(1e-7), 5.199337582192817, 1e-9);
  EXPECT_NEAR(OneSidedQuantile(0.5), 0.0, 1e-12);
  test::ExpectError([] { OneSidedQuantile(0); }, "noise bound", "outside");
  test::ExpectError([] { OneSidedQuantile(0.6); }, "noise bound", "outside");
}

TEST(NoiseBoundTest, TheReadingSigmaAddsTheAdcStep) {
  plant::Scenario s;
  s.sim.sensors[0].noise_std_cm = 0.05;
  s.sim.sensors[1].noise_std_cm = 0.05;
  s.sim.sensors[1].quantize = true;  // 12 bits over 60 cm
  EXPECT_DOUBLE_EQ(ReadingSigmaCm(s, 0), 0.05);
  const double q = 60.0 / 4095.0;
  EXPECT_NEAR(ReadingSigmaCm(s, 1), std::sqrt(0.0025 + q * q / 12), 1e-15);
  EXPECT_EQ(ReadingSigmaCm(s, 2), 0.0);
}

TEST(NoiseBoundTest, TheBoundIsTheFirstSampleTheSignatureReachesZSigma) {
  plant::Scenario s;
  for (auto& o : s.sim.sensors) o.noise_std_cm = 0.05;
  s.sim.sample_time_s = 1;
  const double z = OneSidedQuantile(1e-7);  // threshold 0.26 cm
  std::vector<std::array<double, 3>> twin(8, {20, 20, 20}), faulty = twin;
  for (std::size_t k = 0; k < faulty.size(); ++k) faulty[k][0] += 0.1 * static_cast<double>(k);
  EXPECT_EQ(NoiseLimitedDelay(s, faulty, twin, 1e-7), 3);  // 0.3 >= 0.26 at k = 3
  faulty = twin;
  faulty[5][2] -= 1.001 * z * 0.05;  // just over the threshold, either sign
  EXPECT_EQ(NoiseLimitedDelay(s, faulty, twin, 1e-7), 5);
  faulty[5][2] = 20 - 0.9 * z * 0.05;
  EXPECT_EQ(NoiseLimitedDelay(s, faulty, twin, 1e-7), -1);
  s.sim.sensors[1].noise_std_cm = 0;  // a noise-free sensor: any difference counts
  faulty = twin;
  faulty[6][1] += 1e-9;
  EXPECT_EQ(NoiseLimitedDelay(s, faulty, twin, 1e-7), 6);
}

// Both bounds of every campaign run: the noise bound (here) and the identification bound
// (identification_bound.h), the latter never after the alarm it was taken up to.
TEST(NoiseBoundTest, CampaignRunsCarryTheirBounds) {
  const CampaignSpec spec = LoadCampaignSpec("tests/validation/data/tiny-campaign.json");
  const FdiConfig config = LoadFdiConfig(spec.fdi_path);
  const HostCampaignFdi fdi(FdiObserverSet::Load(spec.models_dir, config.sample_time_s,
                                                 config.band_min_cm, config.band_max_cm),
                            config);
  CampaignRunOptions o;
  o.jobs = 2;
  int separable = 0;
  for (const CampaignRecord& r : RunCampaign(spec, fdi, o)) {
    if (r.day || !IsValveFault(r.fault)) {
      EXPECT_EQ(r.identification_bound_s, -1) << r.index;
    } else if (r.fault == CampaignFault::kControllerFailure) {
      EXPECT_EQ(r.identification_bound_s, 1) << r.index;
    } else if (r.identification_bound_s > 0) {
      ++separable;
      EXPECT_LE(r.identification_bound_s, 120) << r.index;
      if (r.alarm_s >= 0) {
        EXPECT_LE(r.onset_s + r.identification_bound_s, r.alarm_s) << r.index;
      }
    }
    if (r.day || r.fault == CampaignFault::kNone) {
      EXPECT_EQ(r.noise_bound_s, -1) << r.index;
    } else if (r.fault == CampaignFault::kControllerFailure) {
      EXPECT_EQ(r.noise_bound_s, 1) << r.index;
    } else if (r.fault == CampaignFault::kStuckAtMaximum ||
               r.fault == CampaignFault::kStuckAtMinimum) {
      // A valve stuck at an end moves h1 by a few tenths of a cm within seconds.
      EXPECT_GE(r.noise_bound_s, 1) << r.index;
      EXPECT_LE(r.noise_bound_s, 20) << r.index;
    }
  }
  EXPECT_GT(separable, 0);
}

// The figure: with 0.05 cm of noise, stuck at maximum at 150 s moves h1 by 0.27 cm
// (5.2 sigma) about 3 s after the onset; the bound of the paper's scenario says the same.
TEST(NoiseBoundTest, ThePaperScenariosBoundsAreAFewSeconds) {
  const FdiConfig config = LoadFdiConfig("models/fdi.json");
  const HostFdiFactory factory(FdiObserverSet::Load("models/observers", config.sample_time_s,
                                                    config.band_min_cm, config.band_max_cm),
                               config);
  FdiRunOptions o;
  for (const char* name : {"stuck-at-maximum", "stuck-at-minimum", "controller-failure"}) {
    const plant::Scenario s =
        plant::LoadScenario(std::string("models/scenarios/fdi/fdi-") + name + ".json");
    EXPECT_EQ(FirstFaultOnset(s), 150) << name;
    EXPECT_EQ(FirstFaultOnset(WithoutFaults(s)), -1) << name;
    EXPECT_EQ(WithoutFaults(s).events.size() + 1, s.events.size()) << name;
    auto fdi = factory.Make(true);
    ReadingsRecorder readings(150, 1);
    RunFdiScenario(s, fdi.get(), o, nullptr, &readings);
    EXPECT_GT(readings.readings().size(), 1u) << name;
    auto twin = factory.Make(true);
    const double bound = ScenarioNoiseBound(s, readings.readings(), twin.get(), o);
    EXPECT_GE(bound, 1) << name;
    EXPECT_LE(bound, 5) << name;
  }
}

}  // namespace
}  // namespace anfis::validation
