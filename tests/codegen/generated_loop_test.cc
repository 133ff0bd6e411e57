// The generated FDI in closed loop with the simulated rig (validation/fdi_loop.h), against the host
// interpreter (anfis::HostFdiSystem over the JSON models), on every scenario of
// models/fdi-validation.json, the sensor-fault scenarios and the 24 h fault-free campaign.
//
// Double: each FDI runs in its own loop; per sample F_ACT, the candidate, the alarm, the failed
// sensor and the reconfiguration must be identical and every estimate (and command) within 1e-9
// cm (or %). Float: a shadow of the float build steps on the inputs of the generated double loop;
// its worst estimate error against double is measured, printed and bounded, and the float build
// in its own loop must raise the same alarms as the interpreter (printed per run).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/plant/scenario.h"
#include "anfis/validation/fdi_loop.h"
#include "anfis/validation/fdi_validation.h"
#include "fdi_recorder.h"
#include "fdi_tables.h"
#include "float_fdi_tables.h"

namespace anfis {
namespace {

using codegen_test::FdiSample;
using codegen_test::RecordingFdi;
using validation::FdiInLoop;
using validation::LoopFdi;

using GeneratedDouble = FdiInLoop<anfis_fdi::Fdi, double>;
using GeneratedFloat = FdiInLoop<anfis_fdi_float::Fdi, float>;
using Host = FdiInLoop<HostFdiSystem, double>;

struct Setup {
  Setup()
      : spec(validation::LoadValidationSpec("models/fdi-validation.json")),
        config(LoadFdiConfig(spec.fdi_path)),
        set(FdiObserverSet::Load(spec.models_dir, config.sample_time_s, config.band_min_cm,
                                 config.band_max_cm)),
        host_tables(set.Tables(config)) {
    for (const validation::ValidationRun& r : spec.runs) scenarios.push_back(r.scenario);
    // The sensor faults too (failed_sensor and sensor reconfiguration), unless the spec has them.
    for (const char* s : {"fdi-sensor-1-bias", "fdi-sensor-2-bias", "fdi-sensor-3-bias"}) {
      plant::Scenario extra =
          plant::LoadScenario(std::string("models/scenarios/fdi/") + s + ".json");
      const bool listed =
          std::any_of(scenarios.begin(), scenarios.end(),
                      [&](const plant::Scenario& x) { return x.name == extra.name; });
      if (!listed) scenarios.push_back(std::move(extra));
    }
  }
  validation::ValidationSpec spec;
  FdiConfig config;
  FdiObserverSet set;
  runtime::FdiTables<double> host_tables;
  std::vector<plant::Scenario> scenarios;
};

const Setup& Default() {
  static const Setup* s = new Setup;
  return *s;
}

struct LoopRun {
  validation::FdiRunSummary summary;
  std::vector<FdiSample> samples, shadow;
};

LoopRun RunLoop(const plant::Scenario& s, std::unique_ptr<LoopFdi> fdi,
                std::unique_ptr<LoopFdi> shadow = nullptr) {
  RecordingFdi rec(std::move(fdi), std::move(shadow));
  validation::FdiRunOptions options = Default().spec.run_options;
  options.keep_trace = false;
  LoopRun r;
  r.summary = validation::RunFdiScenario(s, &rec, options);
  r.samples = std::move(rec.samples);
  r.shadow = std::move(rec.shadow_samples);
  return r;
}

std::unique_ptr<LoopFdi> MakeHost() { return std::make_unique<Host>(&Default().host_tables); }

// Differences of two runs sample by sample.
struct Comparison {
  std::size_t samples = 0;
  std::size_t decision_mismatches = 0;  // F_ACT, candidate, alarm, failed sensor, reconfigured
  std::size_t first_mismatch = 0;
  std::string first_what;
  double max_estimate_diff_cm = 0;  // x12 ... x32
  double max_mmo_diff_cm = 0;       // the MMO copies (both active)
  double max_command_diff_pct = 0;
  // Samples with something to compare: the comparison is not of two idle FDIs.
  std::size_t f_act = 0, candidates = 0, alarms = 0, failed_sensor = 0, reconfigured = 0;
};

Comparison Compare(const std::vector<FdiSample>& ref, const std::vector<FdiSample>& other) {
  Comparison c;
  c.samples = std::min(ref.size(), other.size());
  EXPECT_EQ(ref.size(), other.size());
  for (std::size_t k = 0; k < c.samples; ++k) {
    const FdiSample& a = ref[k];
    const FdiSample& b = other[k];
    const char* what = a.f_act != b.f_act                   ? "f_act"
                       : a.candidate != b.candidate         ? "candidate"
                       : a.alarm != b.alarm                 ? "alarm"
                       : a.failed_sensor != b.failed_sensor ? "failed_sensor"
                       : a.reconfigured != b.reconfigured   ? "reconfigured"
                                                            : nullptr;
    if (what != nullptr && c.decision_mismatches++ == 0) {
      c.first_mismatch = k;
      c.first_what = what;
    }
    for (int i = 0; i < 6; ++i) {
      c.max_estimate_diff_cm = std::max(c.max_estimate_diff_cm, std::fabs(a.x_hat[i] - b.x_hat[i]));
    }
    if (a.mmo_active && b.mmo_active) {
      for (int i = 0; i < 3; ++i) {
        for (int m = 0; m < 4; ++m) {
          c.max_mmo_diff_cm =
              std::max(c.max_mmo_diff_cm, std::fabs(a.mmo_estimate[i][m] - b.mmo_estimate[i][m]));
        }
      }
    }
    c.max_command_diff_pct =
        std::max({c.max_command_diff_pct, std::fabs(a.u1_cmd_pct - b.u1_cmd_pct),
                  std::fabs(a.u2_cmd_pct - b.u2_cmd_pct)});
    c.f_act += a.f_act;
    c.candidates += a.candidate != runtime::ActuatorFault::kNone;
    c.alarms += a.alarm != runtime::ActuatorFault::kNone;
    c.failed_sensor += a.failed_sensor >= 0;
    c.reconfigured += a.reconfigured;
  }
  return c;
}

void ExpectSameSummary(const validation::FdiRunSummary& a, const validation::FdiRunSummary& b) {
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.detection_s, b.detection_s);
  EXPECT_EQ(a.candidate_s, b.candidate_s);
  EXPECT_EQ(a.alarm_s, b.alarm_s);
  EXPECT_EQ(a.alarm, b.alarm);
  EXPECT_EQ(a.sensor_alarm, b.sensor_alarm);
  EXPECT_EQ(a.sensor_alarm_s, b.sensor_alarm_s);
  EXPECT_EQ(a.reconfigured_s, b.reconfigured_s);
  EXPECT_EQ(a.false_alarms, b.false_alarms);
  EXPECT_NEAR(a.iae_h3_cm_s, b.iae_h3_cm_s, 1e-6);
}

// The double build against the interpreter, and the float shadow against the double build.
struct ScenarioResult {
  Comparison doubles, floats;
};

ScenarioResult CheckScenario(const plant::Scenario& s) {
  SCOPED_TRACE(s.name);
  const LoopRun host = RunLoop(s, MakeHost());
  const LoopRun gen = RunLoop(s, std::make_unique<GeneratedDouble>(&anfis_fdi::kFdiTables),
                              std::make_unique<GeneratedFloat>(&anfis_fdi_float::kFdiTables));
  ScenarioResult r;
  r.doubles = Compare(host.samples, gen.samples);
  EXPECT_EQ(r.doubles.decision_mismatches, 0u)
      << "first at sample " << r.doubles.first_mismatch << ": " << r.doubles.first_what;
  EXPECT_LE(r.doubles.max_estimate_diff_cm, 1e-9);
  EXPECT_LE(r.doubles.max_mmo_diff_cm, 1e-9);
  EXPECT_LE(r.doubles.max_command_diff_pct, 1e-9);
  ExpectSameSummary(host.summary, gen.summary);
  r.floats = Compare(gen.samples, gen.shadow);
  std::printf(
      "%-28s %6zu samples: double |dx| %.2g cm, |du| %.2g %%; float shadow |dx| %.3g cm, "
      "MMO %.3g cm, %zu decision mismatches\n",
      s.name.c_str(), r.doubles.samples, r.doubles.max_estimate_diff_cm,
      r.doubles.max_command_diff_pct, r.floats.max_estimate_diff_cm, r.floats.max_mmo_diff_cm,
      r.floats.decision_mismatches);
  return r;
}

// Worst float error over every scenario (cm), on the inputs of the double loop. Measured for the
// default models: dedicated observers 1e-4 ... 4e-4 cm, MMO copies 4e-4 ... 1.6e-3 cm (printed).
// Float resolution at 70 cm is 4e-6 cm; the recurrent observers feed their own estimate back and
// large consequents cancel.
constexpr double kFloatEstimateBoundCm = 5e-3;
constexpr double kFloatMmoBoundCm = 1e-2;

TEST(GeneratedLoop, DoubleBuildDecidesLikeTheInterpreterInEveryScenario) {
  Comparison total;
  double float_worst = 0, float_mmo_worst = 0;
  std::size_t float_mismatches = 0;
  for (const plant::Scenario& s : Default().scenarios) {
    const ScenarioResult r = CheckScenario(s);
    total.f_act += r.doubles.f_act;
    total.candidates += r.doubles.candidates;
    total.alarms += r.doubles.alarms;
    total.failed_sensor += r.doubles.failed_sensor;
    total.reconfigured += r.doubles.reconfigured;
    float_worst = std::max(float_worst, r.floats.max_estimate_diff_cm);
    float_mmo_worst = std::max(float_mmo_worst, r.floats.max_mmo_diff_cm);
    float_mismatches += r.floats.decision_mismatches;
  }
  // The scenarios exercise every decision the comparison covers.
  EXPECT_GT(total.f_act, 0u);
  EXPECT_GT(total.candidates, 0u);
  EXPECT_GT(total.alarms, 0u);
  EXPECT_GT(total.reconfigured, 0u);
  EXPECT_GT(total.failed_sensor, 0u);
  std::printf(
      "float shadow over all scenarios: worst |x_hat| error %.3g cm, MMO %.3g cm, %zu "
      "samples with another decision\n",
      float_worst, float_mmo_worst, float_mismatches);
  EXPECT_LT(float_worst, kFloatEstimateBoundCm);
  EXPECT_LT(float_mmo_worst, kFloatMmoBoundCm);
  EXPECT_GT(float_worst, 0.0);  // the shadow really is float
}

TEST(GeneratedLoop, DoubleBuildDecidesLikeTheInterpreterOverTheFaultFreeCampaign) {
  // The whole day, also under the sanitizers (about 2 s there, 0.7 s in Release).
  const plant::Scenario& campaign = Default().spec.campaign;
  ASSERT_GE(campaign.duration_s, 24 * 3600.0);
  const ScenarioResult r = CheckScenario(campaign);
  EXPECT_EQ(r.doubles.alarms, 0u);
  std::printf("campaign %.1f h: float shadow worst |x_hat| error %.3g cm\n",
              campaign.duration_s / 3600, r.floats.max_estimate_diff_cm);
  EXPECT_LT(r.floats.max_estimate_diff_cm, kFloatEstimateBoundCm);
}

// The float build in its own loop: the alarms (kind and time) of the interpreter's.
TEST(GeneratedLoop, FloatBuildInTheLoopRaisesTheInterpretersAlarms) {
  std::vector<plant::Scenario> all = Default().scenarios;
  all.push_back(Default().spec.campaign);
  for (const plant::Scenario& s : all) {
    SCOPED_TRACE(s.name);
    const LoopRun host = RunLoop(s, MakeHost());
    const LoopRun fl = RunLoop(s, std::make_unique<GeneratedFloat>(&anfis_fdi_float::kFdiTables));
    std::printf(
        "%-28s interpreter: alarm %s at %g s, sensor %d at %g s | float: alarm %s at %g "
        "s, sensor %d at %g s, F_ACT %g vs %g s\n",
        s.name.c_str(), validation::ActuatorFaultName(host.summary.alarm), host.summary.alarm_s,
        host.summary.sensor_alarm, host.summary.sensor_alarm_s,
        validation::ActuatorFaultName(fl.summary.alarm), fl.summary.alarm_s,
        fl.summary.sensor_alarm, fl.summary.sensor_alarm_s, fl.summary.detection_s,
        host.summary.detection_s);
    EXPECT_EQ(fl.summary.alarm, host.summary.alarm);
    EXPECT_EQ(fl.summary.sensor_alarm, host.summary.sensor_alarm);
    EXPECT_EQ(fl.summary.false_alarms, host.summary.false_alarms);
  }
}

}  // namespace
}  // namespace anfis
