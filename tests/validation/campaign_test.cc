// The evaluation campaign (validation/campaign_*.h): the spec and its errors, scenario i as a pure
// function of (spec, i), the runs and their records, threads and shards, the results file and its
// merge, the report's figures on records made by hand, and the shipped campaigns' seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/random.h"
#include "anfis/plant/scenario.h"
#include "anfis/validation/campaign_report.h"
#include "anfis/validation/campaign_results.h"
#include "anfis/validation/campaign_run.h"
#include "anfis/validation/campaign_scenario.h"
#include "anfis/validation/campaign_spec.h"
#include "anfis/validation/campaign_worst.h"
#include "anfis/validation/host_fdi.h"
#include "anfis/validation/validation_spec.h"
#include "support/expect_error.h"
#include "support/scratch_dir.h"

namespace anfis::validation {
namespace {

constexpr char kTiny[] = "tests/validation/data/tiny-campaign.json";

const CampaignSpec& Tiny() {
  static const CampaignSpec spec = LoadCampaignSpec(kTiny);
  return spec;
}

const HostCampaignFdi& Host() {
  static const HostCampaignFdi* fdi = [] {
    const CampaignSpec& s = Tiny();
    const FdiConfig config = LoadFdiConfig(s.fdi_path);
    return new HostCampaignFdi(FdiObserverSet::Load(s.models_dir, config.sample_time_s,
                                                    config.band_min_cm, config.band_max_cm),
                               config);
  }();
  return *fdi;
}

class CampaignSpecTest : public test::ScratchDirTest {
 protected:
  CampaignSpecTest() : test::ScratchDirTest("campaign_spec") {}

  // The tiny spec with `from` replaced by `to`, written into the scratch folder with its
  // relative paths made absolute (it no longer sits three folders below the root).
  std::string Edited(const std::string& from, const std::string& to) {
    std::string text = ReadFile(kTiny);
    for (const char* key :
         {"models/observers", "models/fdi.json", "models/scenarios/fdi/fdi-no-fault.json"}) {
      const std::string relative = std::string("../../../") + key;
      text.replace(text.find(relative), relative.size(), std::filesystem::absolute(key).string());
    }
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string path = (dir_ / ("edited-" + std::to_string(++edits_) + ".json")).string();
    WriteFileAtomically(path, text);
    return path;
  }

 private:
  int edits_ = 0;
};

TEST_F(CampaignSpecTest, LoadsTheTinySpecWithPathsRelativeToIt) {
  const CampaignSpec& s = Tiny();
  EXPECT_EQ(s.models_dir, "models/observers");
  EXPECT_EQ(s.fdi_path, "models/fdi.json");
  EXPECT_EQ(s.scenario_count(), 18);
  EXPECT_EQ(s.fault_runs.classes.size(), 8u);
  EXPECT_TRUE(s.fault_runs.classes[2].own_step_after);
  EXPECT_EQ(s.fingerprint.size(), 16u);
}

TEST_F(CampaignSpecTest, ErrorsNameTheJsonPointer) {
  test::ExpectErrorNear(
      [&] { LoadCampaignSpec(Edited("\"onset_s\": [200, 300]", "\"onset_s\": [300, 200]")); },
      "/fault_runs/onset_s", "lo <= hi");
  test::ExpectErrorNear(
      [&] { LoadCampaignSpec(Edited("\"seed\": 77", "\"seed\": 77, \"colour\": 1")); }, "/colour",
      "unknown");
  test::ExpectErrorNear(
      [&] { LoadCampaignSpec(Edited("\"sensor_drift\",\n", "\"sensor_drift\", \"jammed\",\n")); },
      "/fault_runs/classes/7", "jammed");
  test::ExpectErrorNear(
      [&] { LoadCampaignSpec(Edited("\"lead_s\": [30, 150]", "\"lead_s\": [30, 250]")); },
      "/fault_runs/step_before", "earliest onset");
  test::ExpectErrorNear([&] { LoadCampaignSpec(Edited("anfis.campaign/1", "anfis.campaign/2")); },
                        "/schema", "anfis.campaign/1");
  test::ExpectErrorNear(
      [&] { LoadCampaignSpec(Edited("\"plant_mismatch\": 0.03", "\"plant_mismatch\": 0.9")); },
      "/rig_variation/plant_mismatch", "outside");
  test::ExpectErrorNear(
      [&] { LoadCampaignSpec(Edited("\"adc_bits\": [11, 14]", "\"adc_bits\": [11.5, 14]")); },
      "/rig_variation/adc_bits", "whole");
}

TEST(CampaignScenarioTest, ScenarioIIsAPureFunctionOfSpecAndI) {
  const CampaignSpec& s = Tiny();
  for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(s.scenario_count()); ++i) {
    const CampaignDraw a = DrawCampaignScenario(s, i), b = DrawCampaignScenario(s, i);
    EXPECT_EQ(DumpJson(plant::ScenarioToJson(BuildCampaignScenario(s, a))),
              DumpJson(plant::ScenarioToJson(BuildCampaignScenario(s, b))));
    EXPECT_EQ(DescribeDraw(a), DescribeDraw(b));
  }
  test::ExpectErrorNear([&] { DrawCampaignScenario(s, 18); }, "tiny-campaign.json",
                        "does not exist");
}

TEST(CampaignScenarioTest, DrawsStayInsideTheSpecAndCycleThroughTheClasses) {
  const CampaignSpec& s = Tiny();
  const FaultRunsSpec& f = s.fault_runs;
  for (int i = 0; i < f.count; ++i) {
    const CampaignDraw d = DrawCampaignScenario(s, static_cast<std::uint64_t>(i));
    EXPECT_EQ(d.fault, f.classes[static_cast<std::size_t>(i) % 8].fault);
    EXPECT_GE(d.onset_s, 200);
    EXPECT_LE(d.onset_s, 300);
    EXPECT_GE(d.h3_cm, 14);
    EXPECT_LE(d.h3_cm, 26);
    EXPECT_GE(d.rig.noise_std_cm, 0.03);
    EXPECT_LE(d.rig.noise_std_cm, 0.08);
    EXPECT_GE(d.rig.adc_bits, 11);
    EXPECT_LE(d.rig.adc_bits, 14);
    for (double m : d.rig.mismatch) EXPECT_LE(std::fabs(m - 1), 0.03 + 1e-15);
    EXPECT_EQ(IsSensorFault(d.fault), d.sensor >= 0);
    const plant::Scenario sc = BuildCampaignScenario(s, d);
    EXPECT_DOUBLE_EQ(sc.duration_s, d.onset_s + 300);
    EXPECT_TRUE(sc.plant_file.empty());  // mismatched: inline
    for (const plant::SetPoint& p : sc.control.set_points) {
      EXPECT_GE(p.h3_cm, 12);
      EXPECT_LE(p.h3_cm, 28);
    }
    if (d.fault == CampaignFault::kStuckAtLastPosition) {
      EXPECT_TRUE(d.step_after.present);  // the class's own step: probability 1
      EXPECT_LE(d.step_after.time_s, 30);
    }
  }
  const CampaignDraw day = DrawCampaignScenario(s, 17);
  EXPECT_TRUE(day.day);
  EXPECT_EQ(day.day_seed, 501u);
  EXPECT_DOUBLE_EQ(BuildCampaignScenario(s, day).duration_s, 3600);
}

TEST(CampaignScenarioTest, TheContinuousParametersRoundTripAndClamp) {
  const CampaignSpec& s = Tiny();
  for (std::uint64_t i = 0; i < 16; ++i) {
    CampaignDraw d = DrawCampaignScenario(s, i);
    const CampaignDraw::Continuous c = d.GetContinuous(s);
    ASSERT_EQ(c.x.size(), c.names.size());
    const std::string before = DumpJson(plant::ScenarioToJson(BuildCampaignScenario(s, d)));
    d.SetContinuous(s, c.x);
    EXPECT_EQ(DumpJson(plant::ScenarioToJson(BuildCampaignScenario(s, d))), before) << i;
    std::vector<double> far(c.x.size(), 1e9);
    d.SetContinuous(s, far);
    const CampaignDraw::Continuous clamped = d.GetContinuous(s);
    for (std::size_t k = 0; k < c.x.size(); ++k) EXPECT_EQ(clamped.x[k], c.hi[k]) << c.names[k];
  }
}

TEST(CampaignRunTest, TheWrittenScenarioRunsToTheSameRecord) {
  const CampaignSpec& s = Tiny();
  const std::string path = ::testing::TempDir() + "campaign-scenario-4.json";
  for (std::uint64_t i : {2u, 4u, 6u}) {
    const CampaignDraw d = DrawCampaignScenario(s, i);
    plant::WriteScenarioFile(path, BuildCampaignScenario(s, d));
    const plant::Scenario back = plant::LoadScenario(path);
    FdiRunOptions o;
    o.keep_trace = false;
    o.iae_window_s = s.fault_runs.after_onset_s;
    auto direct = Host().Make(10);
    auto reloaded = Host().Make(10);
    const FdiRunSummary a = RunFdiScenario(BuildCampaignScenario(s, d), direct.get(), o);
    const FdiRunSummary b = RunFdiScenario(back, reloaded.get(), o);
    EXPECT_EQ(a.alarm_s, b.alarm_s);
    EXPECT_EQ(a.sensor_alarm_s, b.sensor_alarm_s);
    EXPECT_EQ(a.iae_h3_cm_s, b.iae_h3_cm_s);
  }
  std::filesystem::remove(path);
}

TEST(CampaignRunTest, RecordsDoNotDependOnThreadsOrShards) {
  const CampaignSpec& s = Tiny();
  CampaignRunOptions one;
  const std::vector<CampaignRecord> serial = RunCampaign(s, Host(), one);
  ASSERT_EQ(serial.size(), 18u);
  CampaignRunOptions two;
  two.jobs = 2;
  const std::vector<CampaignRecord> threaded = RunCampaign(s, Host(), two);
  std::string a, b;
  for (const CampaignRecord& r : serial) a += CampaignRecordLine(r);
  for (const CampaignRecord& r : threaded) b += CampaignRecordLine(r);
  EXPECT_EQ(a, b);
  std::string sharded;
  std::vector<CampaignRecord> all;
  for (int k = 0; k < 3; ++k) {
    CampaignRunOptions o;
    o.shard = k;
    o.shards = 3;
    for (const CampaignRecord& r : RunCampaign(s, Host(), o)) {
      EXPECT_EQ(r.index % 3, static_cast<std::uint64_t>(k));
      all.push_back(r);
    }
  }
  std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.index < y.index; });
  for (const CampaignRecord& r : all) sharded += CampaignRecordLine(r);
  EXPECT_EQ(a, sharded);
  // The fault runs raise their alarm after their onset, the records say what ran.
  for (const CampaignRecord& r : serial) {
    if (r.alarm != CampaignAlarm::kNone) {
      EXPECT_GE(r.alarm_s, r.onset_s);
    }
    EXPECT_GE(r.actuator_closeness, 0);
    EXPECT_LE(r.actuator_closeness, 2);
    if (r.day) {
      EXPECT_NEAR(r.fault_free_h, 1.0, 1e-9);
    }
  }
}

TEST(CampaignRunTest, AStuckAtMaximumRunIsIdentified) {
  // Scenario 1 of the tiny campaign: CV1 stuck at 100 %, which the default FDI identifies.
  const CampaignRecord r = RunCampaignScenario(Tiny(), DrawCampaignScenario(Tiny(), 1), Host());
  EXPECT_EQ(r.fault, CampaignFault::kStuckAtMaximum);
  EXPECT_TRUE(r.identified());
  EXPECT_GT(r.alarm_s, r.onset_s);
  EXPECT_LT(r.alarm_s - r.onset_s, 60);
  EXPECT_GE(r.t_dt_s, 0);
  EXPECT_GT(r.r_ti, 0);
  EXPECT_EQ(r.r_mi, 0);
  EXPECT_GT(r.reconfigured_s, 0);
}

TEST(CampaignWorstTest, TheSearchNeverReportsLessThanItsStart) {
  WorstCaseOptions o;
  o.starts = 1;
  o.global_evaluations = 6;
  o.local_evaluations = 3;
  const std::vector<WorstCase> w = SearchWorstCases(Tiny(), Host(), o);
  ASSERT_EQ(w.size(), 8u);  // seven fault classes, then the fault-free case
  EXPECT_EQ(w.back().target, "fault_free");
  for (const WorstCase& c : w) {
    EXPECT_GE(c.figure, c.start_figure) << c.target;
    EXPECT_GE(c.evaluations, 1) << c.target;
    EXPECT_LE(c.evaluations, 10) << c.target;
    EXPECT_EQ(c.scenario.name, "worst-" + c.target);
    // The worst draw's record is the record its scenario runs to.
    const CampaignRecord again = RunCampaignScenario(Tiny(), c.draw, Host());
    EXPECT_EQ(CampaignRecordLine(again), CampaignRecordLine(c.record)) << c.target;
  }
  o.jobs = 0;
  test::ExpectErrorNear([&] { SearchWorstCases(Tiny(), Host(), o); }, "worst-case options", "jobs");
}

class CampaignResultsTest : public test::ScratchDirTest {
 protected:
  CampaignResultsTest() : test::ScratchDirTest("campaign_results") {}

  CampaignResults Results(int shard, int shards) const {
    CampaignResults r;
    r.header.spec = kTiny;
    r.header.spec_fingerprint = Tiny().fingerprint;
    r.header.models_fingerprint = ModelsFingerprint(Tiny().models_dir);
    r.header.fdi_fingerprint = FileFingerprint(Tiny().fdi_path);
    r.header.fdi_code = "interpreter";
    r.header.scenarios = 5;
    r.header.shard = shard;
    r.header.shards = shards;
    for (int i = shard; i < 5; i += shards) {
      CampaignRecord c;
      c.index = static_cast<std::uint64_t>(i);
      c.fault = i == 4 ? CampaignFault::kNone : CampaignFault::kStuckAtMinimum;
      c.onset_s = i == 4 ? -1 : 100;
      c.alarm = i % 2 == 0 ? CampaignAlarm::kStuckAtMinimum : CampaignAlarm::kNone;
      c.alarm_s = i % 2 == 0 ? 110 + i : -1;
      c.fault_free_h = 0.5;
      if (i == 3) c.false_alarms.push_back({CampaignAlarm::kSensor2, 42});
      r.records.push_back(c);
    }
    return r;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string WriteText(const std::string& name, const std::string& text) const {
    WriteFileAtomically(Path(name), text);
    return Path(name);
  }
};

TEST_F(CampaignResultsTest, WritesReadsAndMergesShardsToTheWholeRun) {
  const std::string whole = CampaignResultsText(Results(0, 1));
  const std::string a = WriteText("a.jsonl", CampaignResultsText(Results(0, 2)));
  const std::string b = WriteText("b.jsonl", CampaignResultsText(Results(1, 2)));
  EXPECT_EQ(CampaignResultsText(ReadCampaignResults(WriteText("w.jsonl", whole))), whole);
  EXPECT_EQ(CampaignResultsText(MergeCampaignResults({b, a})), whole);
}

TEST_F(CampaignResultsTest, RefusesTruncatedCorruptAndForeignFiles) {
  const std::string text = CampaignResultsText(Results(0, 1));
  test::ExpectErrorNear(
      [&] { ReadCampaignResults(WriteText("t.jsonl", text.substr(0, text.size() - 10))); },
      "t.jsonl:6", "no end");
  const std::size_t third = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);
  test::ExpectErrorNear(
      [&] { ReadCampaignResults(WriteText("short.jsonl", text.substr(0, third + 1))); },
      "short.jsonl:4", "truncated");
  std::string corrupt = text;
  corrupt.replace(corrupt.find("\"r_fd\""), 6, "\"r_fx\"");
  test::ExpectErrorNear([&] { ReadCampaignResults(WriteText("c.jsonl", corrupt)); }, "c.jsonl:2",
                        "r_fd");
  test::ExpectErrorNear([&] { ReadCampaignResults(WriteText("n.jsonl", "{\"schema\": \"x\"}\n")); },
                        "n.jsonl:1", "not a campaign results file");
  CampaignResults other = Results(1, 2);
  other.header.fdi_fingerprint = "0123456789abcdef";
  const std::string a = WriteText("a.jsonl", CampaignResultsText(Results(0, 2)));
  test::ExpectErrorNear(
      [&] {
        MergeCampaignResults({a, WriteText("o.jsonl", CampaignResultsText(other))});
      },
      "o.jsonl", "another FDI configuration");
  test::ExpectErrorNear([&] { MergeCampaignResults({a}); }, "campaign merge",
                        "shard 1/2 is missing");
  test::ExpectErrorNear([&] { MergeCampaignResults({a, a}); }, "a.jsonl", "given twice");
}

TEST_F(CampaignResultsTest, TheReportCountsWhatTheRecordsSay) {
  const CampaignFigures f = ComputeCampaignFigures(Tiny(), Results(0, 1));
  ASSERT_EQ(f.classes.size(), 2u);  // stuck_at_minimum, none
  const ClassFigures& c = f.classes[0];
  EXPECT_EQ(c.runs, 4);
  EXPECT_EQ(c.detected, 2);
  EXPECT_EQ(c.identified, 2);
  EXPECT_EQ(c.alarm.n, 2u);
  EXPECT_EQ(c.alarm.median, 10);  // delays 10 and 12 s: nearest rank
  EXPECT_EQ(c.alarm.max, 12);
  const Interval w = WilsonInterval(2, 4);
  EXPECT_EQ(c.identification_ci.lo, w.lo);
  EXPECT_EQ(f.confusion[0][static_cast<int>(CampaignAlarm::kStuckAtMinimum)], 2);
  EXPECT_EQ(f.confusion[0][static_cast<int>(CampaignAlarm::kNone)], 2);
  EXPECT_EQ(f.confusion[7][static_cast<int>(CampaignAlarm::kStuckAtMinimum)], 1);
  EXPECT_EQ(f.false_alarms, 1);
  EXPECT_DOUBLE_EQ(f.fault_free_h, 2.5);
  EXPECT_DOUBLE_EQ(f.false_alarms_per_1000h, 400);
  ASSERT_EQ(f.fault_free_alarms.size(), 1u);
  EXPECT_DOUBLE_EQ(f.fault_free_alarms[0].at_cumulated_h, 1.5 + 42 / 3600.0);
  const std::string md = CampaignMarkdown(f);
  EXPECT_NE(md.find("| stuck_at_minimum | 4 | 50.0 % ["), std::string::npos) << md;
  EXPECT_EQ(md, CampaignMarkdown(ComputeCampaignFigures(Tiny(), Results(0, 1))));
}

// Every seed of the shipped campaigns differs from every seed of the calibration and of the
// validation spec: the campaign is an unseen test.
TEST(ShippedCampaignsTest, SeedsAreDisjointFromCalibrationAndValidation) {
  std::set<std::uint64_t> used;
  for (const auto& e : std::filesystem::recursive_directory_iterator("models/scenarios")) {
    if (e.path().extension() == ".json")
      used.insert(plant::LoadScenario(e.path().string()).sim.seed);
  }
  const ValidationSpec v = LoadValidationSpec("models/fdi-validation.json");
  std::set<std::uint64_t> used_days;
  for (int d = 0; d < v.random_days.count; ++d)
    used_days.insert(v.random_days.seed + static_cast<std::uint64_t>(d));
  for (const char* path : {"models/campaigns/default.json", "models/campaigns/ci.json"}) {
    const CampaignSpec s = LoadCampaignSpec(path);
    EXPECT_EQ(s.models_dir, "models/observers") << path;
    EXPECT_EQ(s.fdi_path, "models/fdi.json") << path;
    for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(s.scenario_count()); ++i) {
      const CampaignDraw d = DrawCampaignScenario(s, i);
      const plant::Scenario sc = BuildCampaignScenario(s, d);
      EXPECT_EQ(used.count(sc.sim.seed), 0u) << path << " scenario " << i;
      if (d.day) {
        EXPECT_EQ(used_days.count(d.day_seed), 0u) << path << " day " << d.day_seed;
        used.insert(sc.sim.seed);
      }
    }
  }
}

TEST(ShippedCampaignsTest, TheDefaultCampaignHasWhatTheIssueAsks) {
  const CampaignSpec s = LoadCampaignSpec("models/campaigns/default.json");
  EXPECT_GE(s.fault_runs.count, 2000);
  EXPECT_GE(s.days.count, 500);
  EXPECT_DOUBLE_EQ(s.days.day.duration_s, 86400);
  EXPECT_EQ(s.fault_runs.h3_cm.lo, 12);
  EXPECT_EQ(s.fault_runs.h3_cm.hi, 28);
  std::set<CampaignFault> classes;
  for (const FaultClassSpec& c : s.fault_runs.classes) classes.insert(c.fault);
  EXPECT_EQ(classes.size(), static_cast<std::size_t>(kCampaignFaultCount));
}

}  // namespace
}  // namespace anfis::validation
