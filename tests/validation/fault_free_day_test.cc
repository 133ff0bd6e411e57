// The random fault-free days (validation/fault_free_day.h) and the validator's random_days campaign
// (validation/fdi_validation.h): the generator's schedule rules checked on 200 days, its
// determinism, the spec keys and their JSON-pointer errors, and the counting of days with an alarm
// on short days with FDI configurations that can never and that always raise one.
#include "anfis/validation/fault_free_day.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/runtime/fdi_decision.h"
#include "anfis/validation/fdi_validation.h"
#include "support/scratch_dir.h"

namespace anfis::validation {
namespace {

namespace fs = std::filesystem;
using runtime::ActuatorFault;

constexpr char kDayFile[] = "models/scenarios/fdi/fdi-fault-free-day.json";

const plant::Scenario& Base() {
  static const plant::Scenario* const base = new plant::Scenario(plant::LoadScenario(kDayFile));
  return *base;
}

// Whole minutes of a span in s, or -1 when it is not a whole number of minutes.
int WholeMinutes(double span_s) {
  const double m = span_s / 60.0;
  return m == std::round(m) ? static_cast<int>(m) : -1;
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

bool SameEvent(const plant::ScenarioEvent& a, const plant::ScenarioEvent& b) {
  return a.t_s == b.t_s && a.type == b.type && a.index == b.index && a.on == b.on &&
         a.q_cm3_s == b.q_cm3_s && a.valve_fault == b.valve_fault &&
         a.sensor_fault == b.sensor_fault && a.bias_cm == b.bias_cm && a.rate_cm_s == b.rate_cm_s;
}

bool SameSchedule(const plant::Scenario& a, const plant::Scenario& b) {
  if (a.control.set_points.size() != b.control.set_points.size()) return false;
  for (std::size_t i = 0; i < a.control.set_points.size(); ++i) {
    if (a.control.set_points[i].t_s != b.control.set_points[i].t_s ||
        a.control.set_points[i].h3_cm != b.control.set_points[i].h3_cm) {
      return false;
    }
  }
  if (a.events.size() != b.events.size()) return false;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    if (!SameEvent(a.events[i], b.events[i])) return false;
  }
  return true;
}

// ---- The generator.

TEST(RandomFaultFreeDayTest, SameSeedGivesTheSameDay) {
  const RandomDayOptions o;
  const plant::Scenario a = RandomFaultFreeDay(Base(), o, 42);
  const plant::Scenario b = RandomFaultFreeDay(Base(), o, 42);
  EXPECT_TRUE(SameSchedule(a, b));
  EXPECT_EQ(a.sim.seed, b.sim.seed);
  EXPECT_EQ(a.name, "random-day-42");
  EXPECT_EQ(RandomDayName(42), "random-day-42");
  EXPECT_GT(a.events.size(), 20u);  // ~45 min per disturbance over 24 h: ~30 of them
  EXPECT_GT(a.control.set_points.size(), 15u);
}

TEST(RandomFaultFreeDayTest, DifferentSeedsGiveDifferentDaysAndNoise) {
  const RandomDayOptions o;
  std::vector<plant::Scenario> days;
  std::set<std::uint64_t> noise_seeds;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    days.push_back(RandomFaultFreeDay(Base(), o, seed));
    noise_seeds.insert(days.back().sim.seed);
  }
  EXPECT_EQ(noise_seeds.size(), days.size());
  for (std::size_t i = 0; i < days.size(); ++i) {
    for (std::size_t j = i + 1; j < days.size(); ++j) {
      EXPECT_FALSE(SameSchedule(days[i], days[j])) << "seeds " << i << " and " << j;
    }
  }
}

TEST(RandomFaultFreeDayTest, KeepsTheRigAndControlOfTheBase) {
  plant::Scenario base = Base();
  base.control.u2_held_pct = 12.5;
  base.sim.sensors[1].noise_std_cm = 0.07;
  base.events.push_back({});  // a CV1 fault event of the base is not kept
  base.events.back().t_s = base.duration_s;
  const plant::Scenario d = RandomFaultFreeDay(base, RandomDayOptions{}, 3);
  EXPECT_EQ(d.control.u2_held_pct, 12.5);
  EXPECT_EQ(d.control.mode, plant::ControlMode::kClosedLoop);
  EXPECT_EQ(d.sim.sensors[1].noise_std_cm, 0.07);
  EXPECT_EQ(d.sim.sensors[0].noise_std_cm, 0.05);
  EXPECT_TRUE(d.sim.sensors[2].quantize);
  EXPECT_EQ(d.sim.cv1.lag_time_constant_s, 2);
  EXPECT_EQ(d.sim.cv2.lag_time_constant_s, 2);
  EXPECT_EQ(d.sim.sample_time_s, base.sim.sample_time_s);
  EXPECT_EQ(d.plant.tank_height_cm, base.plant.tank_height_cm);
  EXPECT_EQ(d.plant_file, base.plant_file);
  EXPECT_NE(d.sim.seed, base.sim.seed);
  EXPECT_EQ(d.duration_s, 86400);
  for (const plant::ScenarioEvent& e : d.events) {
    EXPECT_TRUE(e.type == plant::EventType::kDrain || e.type == plant::EventType::kInflow)
        << EventTypeName(e.type);
  }
  std::string why;
  EXPECT_TRUE(d.IsValid(&why)) << why;
}

// The rules of fault_free_day.h over 200 days, each checked on its own.
TEST(RandomFaultFreeDayTest, TwoHundredDaysFollowTheScheduleRules) {
  const RandomDayOptions o;
  const double last_s = o.duration_s - o.end_margin_s;
  int inflows = 0, drains = 0;
  int tanks[3] = {0, 0, 0};
  std::set<double> rates;
  std::set<int> set_point_values, set_point_gaps, lengths, gaps;
  for (std::uint64_t seed = 1000; seed < 1200; ++seed) {
    const plant::Scenario d = RandomFaultFreeDay(Base(), o, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::string why;
    ASSERT_TRUE(d.IsValid(&why)) << why;

    const std::vector<plant::SetPoint>& sp = d.control.set_points;
    ASSERT_GE(sp.size(), 2u);
    EXPECT_EQ(sp[0].t_s, 0);
    EXPECT_EQ(sp[0].h3_cm, 20);
    for (std::size_t i = 1; i < sp.size(); ++i) {
      EXPECT_LE(sp[i].t_s, last_s);
      const int gap = WholeMinutes(sp[i].t_s - sp[i - 1].t_s);
      EXPECT_GE(gap, 40);
      EXPECT_LE(gap, 80);
      set_point_gaps.insert(gap);
      EXPECT_EQ(sp[i].h3_cm, std::round(sp[i].h3_cm));
      EXPECT_GE(sp[i].h3_cm, 15);
      EXPECT_LE(sp[i].h3_cm, 25);
      set_point_values.insert(static_cast<int>(sp[i].h3_cm));
    }
    // It stopped only because the next change would have come too late.
    EXPECT_GT(sp.back().t_s + 80 * 60, last_s);

    const std::vector<plant::ScenarioEvent>& ev = d.events;
    ASSERT_EQ(ev.size() % 2, 0u);
    ASSERT_GE(ev.size(), 2u);
    double previous_end_s = o.first_disturbance_after_s;
    for (std::size_t i = 0; i < ev.size(); i += 2) {
      const plant::ScenarioEvent& on = ev[i];
      const plant::ScenarioEvent& off = ev[i + 1];
      EXPECT_GE(on.t_s, 0);
      EXPECT_LE(off.t_s, last_s);
      EXPECT_EQ(on.type, off.type);
      EXPECT_EQ(on.index, off.index);
      ASSERT_GE(on.index, 0);
      ASSERT_LE(on.index, 2);
      ++tanks[on.index];
      const int gap = WholeMinutes(on.t_s - previous_end_s);
      EXPECT_GE(gap, 20);
      EXPECT_LE(gap, 60);
      gaps.insert(gap);
      const int length = WholeMinutes(off.t_s - on.t_s);
      EXPECT_GE(length, 5);
      EXPECT_LE(length, 15);
      lengths.insert(length);
      previous_end_s = off.t_s;
      if (on.type == plant::EventType::kDrain) {
        ++drains;
        EXPECT_TRUE(on.on);
        EXPECT_FALSE(off.on);
      } else {
        ASSERT_EQ(on.type, plant::EventType::kInflow);
        ++inflows;
        EXPECT_TRUE(on.q_cm3_s == 5 || on.q_cm3_s == 10 || on.q_cm3_s == 15) << on.q_cm3_s;
        rates.insert(on.q_cm3_s);
        EXPECT_EQ(off.q_cm3_s, 0);
      }
    }
    // Likewise: had even the longest gap and length (60 + 15 min) fitted, it would have gone on.
    EXPECT_GT(previous_end_s + (60 + 15) * 60, last_s);
  }
  // The draws cover their ranges and the coin is fair to a few standard deviations (~6000 draws).
  const int total = inflows + drains;
  EXPECT_GT(total, 5000);
  EXPECT_NEAR(static_cast<double>(drains) / total, 0.5, 0.03);
  for (int n : tanks) EXPECT_NEAR(static_cast<double>(n) / total, 1.0 / 3.0, 0.03);
  EXPECT_EQ(rates.size(), 3u);
  EXPECT_EQ(set_point_values.size(), 11u);  // 15..25
  EXPECT_EQ(set_point_gaps.size(), 41u);    // 40..80
  EXPECT_EQ(gaps.size(), 41u);              // 20..60
  EXPECT_EQ(lengths.size(), 11u);           // 5..15
}

TEST(RandomFaultFreeDayTest, ShortDayAndOtherOptions) {
  RandomDayOptions o;
  o.duration_s = 7200;
  o.first_set_point_cm = 18;
  o.inflow_levels_cm3_s = {7};
  const plant::Scenario d = RandomFaultFreeDay(Base(), o, 9);
  EXPECT_EQ(d.duration_s, 7200);
  EXPECT_EQ(d.control.set_points[0].h3_cm, 18);
  for (const plant::SetPoint& p : d.control.set_points) EXPECT_LE(p.t_s, 6800);
  for (const plant::ScenarioEvent& e : d.events) {
    EXPECT_LE(e.t_s, 6800);
    if (e.type == plant::EventType::kInflow && e.q_cm3_s > 0) {
      EXPECT_EQ(e.q_cm3_s, 7);
    }
  }
}

TEST(RandomFaultFreeDayTest, InvalidOptionsAndBasesThrow) {
  std::string why;
  EXPECT_TRUE(RandomDayOptions{}.IsValid(&why)) << why;
  const std::vector<std::function<void(RandomDayOptions*)>> bad = {
      [](RandomDayOptions* o) { o->duration_s = 0; },
      [](RandomDayOptions* o) { o->duration_s = NAN; },
      [](RandomDayOptions* o) { o->end_margin_s = -1; },
      [](RandomDayOptions* o) { o->end_margin_s = o->duration_s; },
      [](RandomDayOptions* o) { o->first_set_point_cm = 0; },
      [](RandomDayOptions* o) { o->set_point_min_cm = 26; },
      [](RandomDayOptions* o) { o->set_point_every_lo_min = 0; },
      [](RandomDayOptions* o) { o->set_point_every_hi_min = 39; },
      [](RandomDayOptions* o) { o->first_disturbance_after_s = -60; },
      [](RandomDayOptions* o) { o->disturbance_gap_lo_min = 61; },
      [](RandomDayOptions* o) { o->disturbance_length_hi_min = 2000; },
      [](RandomDayOptions* o) { o->inflow_levels_cm3_s.clear(); },
      [](RandomDayOptions* o) {
        o->inflow_levels_cm3_s = {5, 0};
      },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    RandomDayOptions o;
    bad[i](&o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why)) << "case " << i;
    EXPECT_FALSE(why.empty()) << "case " << i;
    EXPECT_THROW(RandomFaultFreeDay(Base(), o, 1), Error) << "case " << i;
  }
  // Valid options, but a result the base's rig cannot take.
  RandomDayOptions half_sample;
  half_sample.duration_s = 7200.5;
  EXPECT_THROW(RandomFaultFreeDay(Base(), half_sample, 1), Error);
  RandomDayOptions tall;
  tall.set_point_min_cm = 70;
  tall.set_point_max_cm = 80;
  EXPECT_THROW(RandomFaultFreeDay(Base(), tall, 1), Error);
}

// ---- The spec and the run.

class RandomDaysTest : public test::ScratchDirTest {
 protected:
  RandomDaysTest() : test::ScratchDirTest("anfis_random_days_test_") {}
  // The committed day cut to `hours` (events after the end dropped), as a campaign base.
  std::string ShortDay(double hours) {
    nlohmann::ordered_json day = nlohmann::ordered_json::parse(ReadAll(kDayFile));
    day["duration_s"] = hours * 3600;
    nlohmann::ordered_json kept = nlohmann::ordered_json::array();
    for (const auto& e : day["events"]) {
      if (e["t_s"].get<double>() <= hours * 3600) kept.push_back(e);
    }
    day["events"] = kept;
    nlohmann::ordered_json sp = nlohmann::ordered_json::array();
    for (const auto& p : day["control"]["set_points"]) {
      if (p["t_s"].get<double>() <= hours * 3600) sp.push_back(p);
    }
    day["control"]["set_points"] = sp;
    return Write("short-day.json", day);
  }
  static std::string ReadAll(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    EXPECT_NE(f, nullptr) << path;
    std::string s;
    if (f == nullptr) return s;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
    std::fclose(f);
    return s;
  }
  // One fault-free run (no runs of faults: they are tested elsewhere) and a campaign.
  nlohmann::ordered_json Spec(const std::string& campaign, double min_hours,
                              const nlohmann::ordered_json& random_days) {
    nlohmann::ordered_json c = {{"scenario", campaign}, {"min_hours", min_hours}};
    if (!random_days.is_null()) c["random_days"] = random_days;
    return {
        {"schema", "anfis.validation/1"},
        {"runs", {{{"scenario", "models/scenarios/fdi/fdi-no-fault.json"}, {"expect", "none"}}}},
        {"false_alarm_campaign", c}};
  }
  Error LoadError(const nlohmann::ordered_json& random_days) {
    const std::string path = Write("spec.json", Spec(kDayFile, 24, random_days));
    try {
      LoadValidationSpec(path);
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "accepted " << random_days.dump();
    return Error("", "");
  }
  std::string Where(const std::string& key) const {
    return (dir_ / "spec.json").string() + ": /false_alarm_campaign/random_days" + key;
  }
};

TEST_F(RandomDaysTest, SpecKeysAreReadAndTheDayLastsAsLongAsTheCampaign) {
  const ValidationSpec spec = LoadValidationSpec(Write(
      "spec.json", Spec(kDayFile, 24, {{"count", 30}, {"seed", 1}, {"max_days_with_alarm", 2}})));
  EXPECT_EQ(spec.random_days.count, 30);
  EXPECT_EQ(spec.random_days.seed, 1u);
  EXPECT_EQ(spec.random_days.max_days_with_alarm, 2);
  EXPECT_EQ(spec.random_days.day.duration_s, 86400);

  const ValidationSpec two_hours = LoadValidationSpec(
      Write("spec2.json", Spec(ShortDay(2), 1, {{"count", 1}, {"max_days_with_alarm", 0}})));
  EXPECT_EQ(two_hours.random_days.seed, 1u);  // the default
  EXPECT_EQ(two_hours.random_days.day.duration_s, 7200);

  const ValidationSpec none = LoadValidationSpec(Write("spec3.json", Spec(kDayFile, 24, nullptr)));
  EXPECT_EQ(none.random_days.count, 0);
}

TEST_F(RandomDaysTest, BadSpecKeysNameTheirJsonPointer) {
  EXPECT_EQ(LoadError({{"count", 0}, {"max_days_with_alarm", 0}}).where(), Where("/count"));
  EXPECT_EQ(LoadError({{"count", 1001}, {"max_days_with_alarm", 0}}).where(), Where("/count"));
  EXPECT_EQ(LoadError({{"count", 2.5}, {"max_days_with_alarm", 0}}).where(), Where("/count"));
  EXPECT_EQ(LoadError({{"max_days_with_alarm", 0}}).where(), Where("/count"));
  EXPECT_EQ(LoadError({{"count", 3}, {"max_days_with_alarm", -1}}).where(),
            Where("/max_days_with_alarm"));
  EXPECT_EQ(LoadError({{"count", 3}, {"max_days_with_alarm", 4}}).where(),
            Where("/max_days_with_alarm"));
  EXPECT_EQ(LoadError({{"count", 3}}).where(), Where("/max_days_with_alarm"));
  EXPECT_EQ(LoadError({{"count", 3}, {"seed", -1}, {"max_days_with_alarm", 0}}).where(),
            Where("/seed"));
  EXPECT_EQ(LoadError({{"count", 3}, {"max_days_with_alarm", 0}, {"hours", 2}}).where(),
            Where("/hours"));
  EXPECT_EQ(LoadError(nlohmann::ordered_json::array({1, 2})).where(), Where(""));
}

struct Fdi {
  FdiConfig config = LoadFdiConfig("models/fdi.json");
  FdiObserverSet set = FdiObserverSet::Load("models/observers", config.sample_time_s,
                                            config.band_min_cm, config.band_max_cm);
};
const Fdi& TheFdi() {
  static const Fdi* const fdi = new Fdi();  // shared by every test, never destroyed
  return *fdi;
}

using OwningFdi = OwnedFdiInLoop<HostFdiSystem, double>;

// The committed observers under an edited configuration.
class EditedFactory : public LoopFdiFactory {
 public:
  explicit EditedFactory(const std::function<void(runtime::FdiParameters<double>*)>& edit)
      : config_(TheFdi().config) {
    edit(&config_.params);
  }
  std::unique_ptr<LoopFdi> Make(bool reconfigure) const override {
    return std::make_unique<OwningFdi>(
        WithReconfiguration(TheFdi().set.Tables(config_), reconfigure));
  }

 private:
  FdiConfig config_;
};

// Detection and sensor thresholds out of reach: no alarm can ever be raised.
void NeverAlarm(runtime::FdiParameters<double>* p) {
  p->actuator.eta_a_threshold = 1e300;
  for (auto& row : p->sensor_alarms.threshold) {
    for (double& v : row) v = 1e300;
  }
}

// Every decision function that points at L2 has a threshold of 1e-12 cm^2 (thresholds must be
// > 0; the others are out of reach): noise alone raises a sensor alarm on L2.
void AlwaysL2Alarm(runtime::FdiParameters<double>* p) {
  NeverAlarm(p);
  for (int state = 0; state < 3; ++state) {
    p->sensor_alarms.threshold[state][runtime::DecisionFunctionFor(state, 1)] = 1e-12;
  }
}

TEST_F(RandomDaysTest, CountsTheDaysWithAnAlarmAgainstTheBound) {
  const std::string base = ShortDay(2);
  const ValidationSpec spec = LoadValidationSpec(
      Write("spec.json", Spec(base, 1, {{"count", 2}, {"seed", 7}, {"max_days_with_alarm", 1}})));

  const ValidationSummary quiet = RunValidation(spec, EditedFactory(NeverAlarm));
  ASSERT_TRUE(quiet.random_days_run);
  EXPECT_EQ(quiet.random_days.days, 2);
  EXPECT_EQ(quiet.random_days.hours_per_day, 2);
  EXPECT_TRUE(quiet.random_days.alarms.empty());
  EXPECT_TRUE(quiet.random_days.overflows.empty());
  EXPECT_TRUE(quiet.random_days.failures.empty());
  EXPECT_TRUE(quiet.passed);
  EXPECT_EQ(quiet.random_days.Brief(), "random days: 2 x 2 h, 0 with an alarm, limit 1: pass");
  EXPECT_NE(quiet.Table().find("random days: 2 x 2 h, 0 with an alarm, limit 1: pass"),
            std::string::npos);

  FILE* sink = std::tmpfile();
  ASSERT_NE(sink, nullptr);
  ProgressOptions po;
  po.stream = sink;
  po.mode = ProgressMode::kLines;
  po.line_every = 1;
  ProgressReporter reporter("random days", 2, po);
  const ValidationSummary noisy =
      RunValidation(spec, EditedFactory(AlwaysL2Alarm), nullptr, &reporter);
  std::rewind(sink);
  std::string printed;
  for (int ch; (ch = std::fgetc(sink)) != EOF;) printed += static_cast<char>(ch);
  std::fclose(sink);
  EXPECT_NE(printed.find("2/2"), std::string::npos) << printed;
  EXPECT_NE(printed.find("2 with an alarm"), std::string::npos) << printed;

  ASSERT_EQ(noisy.random_days.alarms.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const RandomDayAlarm& a = noisy.random_days.alarms[i];
    EXPECT_EQ(a.seed, 7 + i);
    EXPECT_EQ(a.sensor_alarm, 1);
    EXPECT_GE(a.sensor_alarm_s, 0);
    EXPECT_LT(a.sensor_alarm_s, 7200);
    EXPECT_EQ(a.alarm, ActuatorFault::kNone);
    EXPECT_EQ(a.Brief().rfind("seed " + std::to_string(7 + i) + ": sensor alarm L2 at ", 0), 0u)
        << a.Brief();
  }
  ASSERT_EQ(noisy.random_days.failures.size(), 1u);
  EXPECT_EQ(noisy.random_days.failures[0], "2 of 2 random days with an alarm, limit 1");
  EXPECT_FALSE(noisy.passed);
  EXPECT_NE(noisy.random_days.Brief().find("2 with an alarm (seed 7: sensor alarm L2 at "),
            std::string::npos)
      << noisy.random_days.Brief();
  EXPECT_TRUE(EndsWith(noisy.random_days.Brief(), "limit 1: FAIL")) << noisy.random_days.Brief();

  // JUnit: one testcase "random-days", failed, naming the seeds.
  const std::string xml = noisy.JUnitXml("s");
  EXPECT_NE(xml.find("name=\"random-days\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("seed 8: sensor alarm L2"), std::string::npos) << xml;
  const std::string ok_xml = quiet.JUnitXml("s");
  EXPECT_NE(ok_xml.find("<testcase classname=\"s\" name=\"random-days\"/>"), std::string::npos)
      << ok_xml;
  EXPECT_NE(ok_xml.find("tests=\"3\""), std::string::npos) << ok_xml;  // run, campaign, days
}

TEST_F(RandomDaysTest, BriefListsActuatorAndSensorAlarms) {
  RandomDaysResult r;
  r.days = 30;
  r.hours_per_day = 24;
  r.max_days_with_alarm = 2;
  r.alarms.push_back({4, ActuatorFault::kStuckAtLastPosition, 52118, -1, -1});
  r.alarms.push_back({19, ActuatorFault::kStuckAtMinimum, 100, 0, 90});
  EXPECT_EQ(r.Brief(),
            "random days: 30 x 24 h, 2 with an alarm (seed 4: stuck_at_last_position at 52118 s, "
            "seed 19: stuck_at_minimum at 100 s, sensor alarm L1 at 90 s), limit 2: pass");
  r.overflows.push_back(5);
  r.failures.push_back("random day seed 5: overflow");
  EXPECT_TRUE(EndsWith(r.Brief(), "at 90 s), 1 with an overflow, limit 2: FAIL")) << r.Brief();
}

}  // namespace
}  // namespace anfis::validation
