// The FDI in closed loop with the simulated rig (validation/fdi_loop.h), the validator
// (fdi_validation.h) and the calibration (fdi_calibration.h), with the host interpreter over the
// committed observers and models/fdi.json: the trace's columns and the summary recomputed from
// it, the IAE with and without the eq. (24) reconfiguration, validation specs rejected with the
// JSON path, well-formed and escaped JUnit XML, and a calibration that is deterministic, follows
// its documented rule and reproduces the committed configuration.
#include "anfis/validation/fdi_loop.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/validation/campaign_scenario.h"
#include "anfis/validation/campaign_spec.h"
#include "anfis/validation/fdi_calibration.h"
#include "anfis/validation/fdi_validation.h"
#include "support/scratch_dir.h"

namespace anfis::validation {
namespace {

namespace fs = std::filesystem;
using runtime::ActuatorFault;

// The host interpreter, owning its tables.
using HostFdi = OwnedFdiInLoop<HostFdiSystem, double>;

class HostFactory : public LoopFdiFactory, public CalibrationFdiFactory {
 public:
  HostFactory(const FdiObserverSet* set, FdiConfig config)
      : set_(set), config_(std::move(config)) {}
  std::unique_ptr<LoopFdi> Make(bool reconfigure) const override {
    return std::make_unique<HostFdi>(WithReconfiguration(set_->Tables(config_), reconfigure));
  }
  std::unique_ptr<LoopFdi> Make(const FdiConfig& config) const override {
    return std::make_unique<HostFdi>(set_->Tables(config));
  }

 private:
  const FdiObserverSet* set_;
  FdiConfig config_;
};

// The committed FDI (models/fdi.json, the one-step forms) and the free-run variant (the paper's
// decision forms, models/fdi-variants/free-run.json), whose calibration rule some tests pin.
struct Committed {
  FdiConfig config = LoadFdiConfig("models/fdi.json");
  FdiConfig free_run = LoadFdiConfig("models/fdi-variants/free-run.json");
  FdiObserverSet set = FdiObserverSet::Load("models/observers", config.sample_time_s,
                                            config.band_min_cm, config.band_max_cm);
  HostFactory factory{&set, config};
  HostFactory free_run_factory{&set, free_run};
};
const Committed& TheFdi() {
  static const Committed* const fdi = new Committed();  // shared by every test, never destroyed
  return *fdi;
}

const char* const kFaultScenarios[] = {
    "models/scenarios/fdi/fdi-stuck-at-minimum.json",
    "models/scenarios/fdi/fdi-stuck-at-maximum.json",
    "models/scenarios/fdi/fdi-stuck-at-last-position.json",
    "models/scenarios/fdi/fdi-controller-failure.json",
};

FdiRunSummary RunWith(const plant::Scenario& s, bool reconfigure, Log* trace = nullptr) {
  const std::unique_ptr<LoopFdi> fdi = TheFdi().factory.Make(reconfigure);
  return RunFdiScenario(s, fdi.get(), FdiRunOptions{}, trace);
}

// First time at which column `name` is non-zero, or -1.
double FirstNonZero(const Log& trace, const std::string& name) {
  const std::vector<double>& t = trace.Column("t_s");
  const std::vector<double>& v = trace.Column(name);
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (v[k] != 0) return t[k];
  }
  return -1;
}

// ---- The trace.
// The columns come from the runtime's output field list (runtime/fdi_fields.h) now; they keep the
// order they had when they were listed by hand (the reference below is that hand-made list).
TEST(FdiLoopTest, TraceColumnsKeepTheirOrder) {
  std::vector<std::string> c = {
      "t_s",        "u1_pct",     "u2_pct",     "h1_cm",      "h2_cm",      "h3_cm",      "r_h3_cm",
      "h1_true_cm", "h2_true_cm", "h3_true_cm", "u1_cmd_pct", "u1_loop_ma", "cv1_pos_pct"};
  for (const char* x : {"x12", "x13", "x21", "x23", "x31", "x32"})
    c.push_back(std::string(x) + "_cm");
  for (int i = 1; i <= 3; ++i) {
    for (int m = 1; m <= 3; ++m) c.push_back("eta_" + std::to_string(m) + std::to_string(i));
  }
  c.push_back("eta_a");
  c.push_back("detection");
  c.push_back("one_step_residual_cm");
  c.push_back("f_act");
  for (const char* what : {"_x_", "_f_"}) {
    for (int i = 1; i <= 3; ++i) {
      for (const char* l : {"A", "B", "C", "U"}) c.push_back("mmo" + std::to_string(i) + what + l);
    }
  }
  for (const char* x : {"loop_lost", "candidate", "alarm", "failed_sensor", "reconfigured",
                        "cv1_fault", "spill_cm3"}) {
    c.push_back(x);
  }
  EXPECT_EQ(FdiTraceColumns(), c);
}

TEST(FdiLoopTest, TraceHasTheDocumentedColumns) {
  const std::vector<std::string>& c = FdiTraceColumns();
  // 13 rig and plant columns, 6 estimates, 9 decision functions, eta_a, detection, the one-step
  // residual, f_act, 12 MMO estimates, 12 MMO error functions, 7 flags and counters.
  EXPECT_EQ(c.size(), 13u + 6 + 9 + 4 + 12 + 12 + 7);
  const std::vector<std::string> rig(c.begin(), c.begin() + 6);
  EXPECT_EQ(rig, RigLogColumns());
  for (const char* name : {"r_h3_cm",
                           "h3_true_cm",
                           "u1_cmd_pct",
                           "u1_loop_ma",
                           "x12_cm",
                           "x32_cm",
                           "eta_11",
                           "eta_33",
                           "eta_a",
                           "detection",
                           "one_step_residual_cm",
                           "f_act",
                           "mmo1_x_A",
                           "mmo3_x_U",
                           "mmo2_f_C",
                           "candidate",
                           "alarm",
                           "reconfigured",
                           "cv1_fault",
                           "spill_cm3"}) {
    EXPECT_EQ(std::count(c.begin(), c.end(), name), 1) << name;
  }

  const plant::Scenario s = plant::LoadScenario(kFaultScenarios[1]);
  Log trace;
  const FdiRunSummary sum = RunWith(s, true, &trace);
  EXPECT_EQ(trace.columns, FdiTraceColumns());
  std::string why;
  EXPECT_TRUE(trace.IsValid(&why)) << why;
  ASSERT_EQ(trace.rows(), sum.samples + 1);
  EXPECT_EQ(trace.rows(), static_cast<std::size_t>(s.duration_s / s.sim.sample_time_s) + 1);
  EXPECT_EQ(trace.Column("t_s").back(), s.duration_s);
  // Values sit under their names: the latched alarm in the last row is the run's alarm.
  EXPECT_EQ(trace.Column("alarm").back(), static_cast<double>(sum.alarm));
  // A rig log of the run: it writes and reads back through the strict CSV reader.
  const Log back = ParseLogCsv(FormatLogCsv(trace), "trace");
  EXPECT_EQ(back.columns, trace.columns);

  FdiRunOptions no_trace;
  no_trace.keep_trace = false;
  Log empty;
  const std::unique_ptr<LoopFdi> fdi = TheFdi().factory.Make(true);
  const FdiRunSummary again = RunFdiScenario(s, fdi.get(), no_trace, &empty);
  EXPECT_TRUE(empty.columns.empty());
  EXPECT_EQ(again.alarm_s, sum.alarm_s);  // the trace is an output, not an influence
}

// The summary, recomputed from its own trace.
TEST(FdiLoopTest, SummaryTimesAreConsistentWithTheTrace) {
  for (const char* path : kFaultScenarios) {
    SCOPED_TRACE(path);
    const plant::Scenario s = plant::LoadScenario(path);
    Log trace;
    const FdiRunSummary w = RunWith(s, true, &trace);
    EXPECT_EQ(w.name, s.name);
    ASSERT_GT(w.fault_at_s, 0);
    EXPECT_NE(w.fault, plant::ValveFault::kNone);
    EXPECT_LE(w.fault_at_s, w.detection_s);
    EXPECT_LE(w.detection_s, w.candidate_s);
    EXPECT_LE(w.candidate_s, w.alarm_s);
    EXPECT_EQ(w.alarm_s, w.reconfigured_s);
    EXPECT_EQ(w.alarm, ExpectedAlarm(w.fault));
    EXPECT_EQ(w.detection_s, FirstNonZero(trace, "f_act"));
    EXPECT_EQ(w.candidate_s, FirstNonZero(trace, "candidate"));
    EXPECT_EQ(w.alarm_s, FirstNonZero(trace, "alarm"));
    EXPECT_EQ(w.reconfigured_s, FirstNonZero(trace, "reconfigured"));
    EXPECT_EQ(w.false_detection_s, -1);

    // IAE of the true h3 over [fault, fault + window), the window's last sample excluded.
    EXPECT_EQ(w.iae_from_s, w.fault_at_s);
    EXPECT_EQ(w.iae_to_s, std::min(s.duration_s, w.fault_at_s + FdiRunOptions{}.iae_window_s));
    const std::vector<double>& t = trace.Column("t_s");
    const std::vector<double>& r = trace.Column("r_h3_cm");
    const std::vector<double>& h3 = trace.Column("h3_true_cm");
    double iae = 0;
    plant::Levels peak{0, 0, 0};
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] >= w.iae_from_s && t[k] < w.iae_to_s)
        iae += s.sim.sample_time_s * std::fabs(r[k] - h3[k]);
      for (std::size_t i = 0; i < 3; ++i) {
        peak[i] = std::max(peak[i], trace.Column("h" + std::to_string(i + 1) + "_true_cm")[k]);
      }
    }
    EXPECT_NEAR(w.iae_h3_cm_s, iae, 1e-9 * iae);
    EXPECT_EQ(w.peak_levels_cm, peak);
    EXPECT_EQ(w.overflowed, trace.Column("spill_cm3").back() > 0);

    // Without the hand-over the run is the same up to the alarm, then never reconfigures.
    const FdiRunSummary wo = RunWith(s, false);
    EXPECT_EQ(wo.detection_s, w.detection_s);
    EXPECT_EQ(wo.alarm_s, w.alarm_s);
    EXPECT_EQ(wo.alarm, w.alarm);
    EXPECT_EQ(wo.reconfigured_s, -1);
  }
}

// The one-step detection may rise on a fault-free run (its threshold is a stated false-alarm
// rate, the MMOs reject the change); the free-run detection stays below its threshold.
TEST(FdiLoopTest, FaultFreeRunHasNoTimes) {
  const plant::Scenario s = plant::LoadScenario("models/scenarios/fdi/fdi-no-fault.json");
  const Committed* c = &TheFdi();
  for (const HostFactory* f : {&c->factory, &c->free_run_factory}) {
    SCOPED_TRACE(f == &c->factory ? "committed" : "free run");
    const std::unique_ptr<LoopFdi> fdi = f->Make(true);
    const FdiRunSummary w = RunFdiScenario(s, fdi.get());
    EXPECT_EQ(w.fault, plant::ValveFault::kNone);
    EXPECT_EQ(w.fault_at_s, -1);
    EXPECT_EQ(w.alarm, ActuatorFault::kNone);
    EXPECT_EQ(w.alarm_s, -1);
    EXPECT_EQ(w.reconfigured_s, -1);
    EXPECT_EQ(w.sensor_alarm, -1);
    EXPECT_EQ(w.false_alarms, 0);
    EXPECT_EQ(w.iae_from_s, 0);
    EXPECT_GT(w.max_detection_fault_free, 0);
    if (f == &c->free_run_factory) {
      EXPECT_LT(w.max_detection_fault_free, c->free_run.params.actuator.eta_a_threshold);
      EXPECT_EQ(w.detection_s, -1);
    }
  }
}

// Eq. (24) is what keeps h3 at its set point once CV1 fails.
TEST(FdiLoopTest, ReconfigurationLowersTheIaeOnEveryFault) {
  for (const char* path : kFaultScenarios) {
    SCOPED_TRACE(path);
    const plant::Scenario s = plant::LoadScenario(path);
    const FdiRunSummary with = RunWith(s, true);
    const FdiRunSummary without = RunWith(s, false);
    EXPECT_GT(without.iae_h3_cm_s, 2 * with.iae_h3_cm_s);
    EXPECT_FALSE(with.overflowed);
    EXPECT_GE(with.settled_s, 0);
  }
}

TEST(FdiLoopTest, RefusesOpenLoopScenariosAndBadOptions) {
  const std::unique_ptr<LoopFdi> fdi = TheFdi().factory.Make(true);
  try {
    RunFdiScenario(plant::LoadScenario("models/scenarios/open-loop-steps.json"), fdi.get());
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.what_only().find("closed-loop"), std::string::npos) << e.what();
  }
  FdiRunOptions bad;
  bad.iae_window_s = 0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_THROW(RunFdiScenario(plant::LoadScenario(kFaultScenarios[0]), fdi.get(), bad), Error);
}

TEST(FdiLoopTest, AlarmNames) {
  EXPECT_STREQ(ActuatorFaultName(ActuatorFault::kStuckAtLastPosition), "stuck_at_last_position");
  EXPECT_STREQ(ActuatorFaultName(ActuatorFault::kControllerFailure), "controller_failure");
  EXPECT_EQ(ExpectedAlarm(plant::ValveFault::kStuckAtMinimum), ActuatorFault::kStuckAtMinimum);
  EXPECT_EQ(ExpectedAlarm(plant::ValveFault::kNone), ActuatorFault::kNone);
}

// ---- Validation specs.
class SpecTest : public test::ScratchDirTest {
 protected:
  SpecTest() : test::ScratchDirTest("anfis_fdi_spec_test_") {}
  static nlohmann::ordered_json Spec() {
    return {{"schema", "anfis.validation/1"},
            {"runs",
             {{{"scenario", "models/scenarios/fdi/fdi-no-fault.json"}, {"expect", "none"}},
              {{"scenario", "models/scenarios/fdi/fdi-stuck-at-maximum.json"},
               {"expect", "stuck_at_maximum"},
               {"max_alarm_delay_s", 600}}}}};
  }
  // The Error of loading the spec after `edit`.
  Error LoadError(const std::function<void(nlohmann::ordered_json*)>& edit,
                  std::string* path_out = nullptr) {
    nlohmann::ordered_json j = Spec();
    edit(&j);
    const std::string path = Write("spec.json", j);
    if (path_out != nullptr) *path_out = path;
    try {
      LoadValidationSpec(path);
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "accepted";
    return Error("", "");
  }
};

TEST_F(SpecTest, LoadsAValidSpec) {
  const std::string path = Write("spec.json", Spec());
  const ValidationSpec spec = LoadValidationSpec(path);
  EXPECT_EQ(spec.source, path);
  EXPECT_EQ(spec.models_dir, "models/observers");
  EXPECT_EQ(spec.fdi_path, "models/fdi.json");
  ASSERT_EQ(spec.runs.size(), 2u);
  EXPECT_EQ(spec.runs[1].expect, ActuatorFault::kStuckAtMaximum);
  EXPECT_EQ(spec.runs[1].max_alarm_delay_s, 600);
  EXPECT_EQ(spec.runs[0].max_alarm_delay_s, -1);
  EXPECT_EQ(spec.runs[1].scenario.name, "fdi-stuck-at-maximum");
  EXPECT_TRUE(spec.campaign_path.empty());
}

TEST_F(SpecTest, BadSchema) {
  const Error e = LoadError([](nlohmann::ordered_json* j) { (*j)["schema"] = "anfis.fdi/1"; });
  EXPECT_EQ(e.where(), (dir_ / "spec.json").string() + ": /schema") << e.what();
  EXPECT_NE(e.what_only().find("anfis.validation/1"), std::string::npos) << e.what();
}

TEST_F(SpecTest, UnknownKeys) {
  const std::string spec = (dir_ / "spec.json").string();
  EXPECT_EQ(LoadError([](nlohmann::ordered_json* j) { (*j)["iae_window"] = 600; }).where(),
            spec + ": /iae_window");
  EXPECT_EQ(
      LoadError([](nlohmann::ordered_json* j) { (*j)["runs"][1]["max_delay_s"] = 3; }).where(),
      spec + ": /runs/1/max_delay_s");
}

TEST_F(SpecTest, MissingScenarioFileNamesTheJsonPathAndTheFile) {
  const Error e = LoadError([](nlohmann::ordered_json* j) {
    (*j)["runs"][1]["scenario"] = "models/scenarios/fdi/no-such-scenario.json";
  });
  EXPECT_EQ(e.where(), (dir_ / "spec.json").string() +
                           ": /runs/1/scenario: models/scenarios/fdi/no-such-scenario.json")
      << e.what();
}

TEST_F(SpecTest, OpenLoopScenarioIsRefused) {
  const Error e = LoadError([](nlohmann::ordered_json* j) {
    (*j)["runs"][0]["scenario"] = "models/scenarios/open-loop-steps.json";
  });
  EXPECT_EQ(e.where(), (dir_ / "spec.json").string() + ": /runs/0/scenario") << e.what();
  EXPECT_NE(e.what_only().find("closed-loop"), std::string::npos) << e.what();
}

TEST_F(SpecTest, OtherBadFields) {
  const std::string spec = (dir_ / "spec.json").string();
  const Error no_runs =
      LoadError([](nlohmann::ordered_json* j) { (*j)["runs"] = nlohmann::ordered_json::array(); });
  EXPECT_EQ(no_runs.where(), spec + ": /runs");
  const Error expect =
      LoadError([](nlohmann::ordered_json* j) { (*j)["runs"][0]["expect"] = "stuck"; });
  EXPECT_EQ(expect.where(), spec + ": /runs/0/expect");
  const Error delay =
      LoadError([](nlohmann::ordered_json* j) { (*j)["runs"][1]["max_alarm_delay_s"] = -3; });
  EXPECT_EQ(delay.where(), spec + ": /runs/1/max_alarm_delay_s");
  // A campaign shorter than its min_hours is refused at load, not after the run.
  const Error campaign = LoadError([](nlohmann::ordered_json* j) {
    (*j)["false_alarm_campaign"] = {{"scenario", "models/scenarios/fdi/fdi-no-fault.json"},
                                    {"min_hours", 2}};
  });
  EXPECT_EQ(campaign.where(), spec + ": /false_alarm_campaign/scenario");
  EXPECT_NE(campaign.what_only().find("min_hours"), std::string::npos) << campaign.what();
  EXPECT_THROW(LoadValidationSpec((dir_ / "none.json").string()), Error);
}

// ---- JUnit XML, checked by a small well-formedness parser: prolog, balanced elements,
// attribute values quoted and free of raw '<' and of '&' outside an entity.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;  // as written (entities not decoded)
  int depth = 0;
};

// One of the five predefined entities, or a decimal character reference &#N; of a character XML
// 1.0 allows (tab, newline, carriage return, or >= 0x20).
bool ValidEntityAt(const std::string& s, std::size_t i) {
  for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) {
    if (s.compare(i, std::char_traits<char>::length(e), e) == 0) return true;
  }
  if (s.compare(i, 2, "&#") != 0) return false;
  std::size_t j = i + 2;
  long code = 0;
  while (j < s.size() && j < i + 9 && std::isdigit(static_cast<unsigned char>(s[j]))) {
    code = code * 10 + (s[j] - '0');
    ++j;
  }
  if (j == i + 2 || j >= s.size() || s[j] != ';') return false;
  return code == 0x9 || code == 0xA || code == 0xD || (code >= 0x20 && code <= 0x10FFFF);
}

bool ParseXml(const std::string& x, std::vector<XmlElement>* out, std::string* error) {
  std::size_t i = 0;
  auto fail = [&](const std::string& what) {
    *error = what + " at byte " + std::to_string(i);
    return false;
  };
  if (x.compare(0, 5, "<?xml") != 0) return fail("no prolog");
  i = x.find("?>");
  if (i == std::string::npos) return fail("unterminated prolog");
  i += 2;
  std::vector<std::string> open;
  bool root_seen = false;
  while (i < x.size()) {
    if (x[i] != '<') {
      if (x[i] == '&' && !ValidEntityAt(x, i)) return fail("raw '&' in text");
      if (open.empty() && !std::isspace(static_cast<unsigned char>(x[i]))) {
        return fail("text outside the root");
      }
      ++i;
      continue;
    }
    if (x.compare(i, 2, "</") == 0) {
      const std::size_t end = x.find('>', i);
      if (end == std::string::npos) return fail("unterminated end tag");
      const std::string name = x.substr(i + 2, end - i - 2);
      if (open.empty() || open.back() != name) return fail("unbalanced </" + name + ">");
      open.pop_back();
      i = end + 1;
      continue;
    }
    if (open.empty() && root_seen) return fail("second root element");
    XmlElement e;
    e.depth = static_cast<int>(open.size());
    ++i;
    while (i < x.size() && (std::isalnum(static_cast<unsigned char>(x[i])) || x[i] == '_')) {
      e.name += x[i++];
    }
    if (e.name.empty()) return fail("element without a name");
    bool self_closing = false;
    while (true) {
      while (i < x.size() && std::isspace(static_cast<unsigned char>(x[i]))) ++i;
      if (i >= x.size()) return fail("unterminated start tag");
      if (x.compare(i, 2, "/>") == 0) {
        self_closing = true;
        i += 2;
        break;
      }
      if (x[i] == '>') {
        ++i;
        break;
      }
      std::string key;
      while (i < x.size() && (std::isalnum(static_cast<unsigned char>(x[i])) || x[i] == '_')) {
        key += x[i++];
      }
      if (key.empty() || x.compare(i, 2, "=\"") != 0) return fail("bad attribute");
      i += 2;
      const std::size_t end = x.find('"', i);
      if (end == std::string::npos) return fail("unterminated attribute");
      const std::string value = x.substr(i, end - i);
      for (std::size_t j = 0; j < value.size(); ++j) {
        if (value[j] == '<') return fail("raw '<' in attribute " + key);
        if (value[j] == '&' && !ValidEntityAt(value, j)) return fail("raw '&' in " + key);
      }
      if (!e.attributes.emplace(key, value).second) return fail("duplicate attribute " + key);
      i = end + 1;
    }
    root_seen = true;
    if (!self_closing) open.push_back(e.name);
    out->push_back(std::move(e));
  }
  if (!open.empty()) return fail("unclosed <" + open.back() + ">");
  if (!root_seen) return fail("no root element");
  return true;
}

std::vector<XmlElement> Elements(const std::vector<XmlElement>& all, const std::string& name) {
  std::vector<XmlElement> r;
  for (const XmlElement& e : all) {
    if (e.name == name) r.push_back(e);
  }
  return r;
}

TEST(JUnitXmlTest, CountsRunsAndFailuresAndEscapes) {
  ValidationSummary sum;
  const char* const names[] = {"plain", "a<b>&\"c\"", "tab\there & 'quote'"};
  for (int i = 0; i < 3; ++i) {
    ValidationRunResult r;
    r.with_reconfiguration.name = names[i];
    if (i == 1) r.failures = {"alarm x < y & \"z\"", "2 false alarm(s)"};
    if (i == 2) r.failures = {"overflow (12.5 cm^3 spilled) > limit"};
    sum.runs.push_back(std::move(r));
  }
  sum.campaign_run = true;
  sum.campaign.name = "day & night";
  sum.campaign_failures = {"sensor alarm on L2 at 3600 s"};
  const std::string xml = sum.JUnitXml("suite \"<x>\"");

  std::vector<XmlElement> elements;
  std::string error;
  ASSERT_TRUE(ParseXml(xml, &elements, &error)) << error << "\n" << xml;
  ASSERT_FALSE(elements.empty());
  EXPECT_EQ(elements[0].name, "testsuite");
  EXPECT_EQ(elements[0].attributes["tests"], "4");
  EXPECT_EQ(elements[0].attributes["failures"], "3");
  EXPECT_EQ(elements[0].attributes["name"], "suite &quot;&lt;x&gt;&quot;");
  const std::vector<XmlElement> cases = Elements(elements, "testcase");
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].attributes.at("name"), "plain");
  EXPECT_EQ(cases[1].attributes.at("name"), "a&lt;b&gt;&amp;&quot;c&quot;");
  EXPECT_EQ(cases[3].attributes.at("name"), "day &amp; night");
  const std::vector<XmlElement> failures = Elements(elements, "failure");
  ASSERT_EQ(failures.size(), 3u);
  for (const XmlElement& f : failures) EXPECT_EQ(f.depth, 2);
  // Both failures of one run in one message.
  EXPECT_EQ(failures[0].attributes.at("message"),
            "alarm x &lt; y &amp; &quot;z&quot;; 2 false alarm(s)");
  EXPECT_EQ(xml.find("<b>"), std::string::npos);

  // Control characters: XML 1.0 forbids the C0 ones but tab, newline and carriage return even as
  // references; those three become references (a raw one in an attribute reads as a space).
  ValidationSummary ctl;
  ctl.runs.resize(1);
  ctl.runs[0].with_reconfiguration.name = std::string("bell\x01 esc\x1b\tline\nnext\r");
  ctl.runs[0].failures = {std::string("nul\0byte", 8)};
  const std::string ctl_xml = ctl.JUnitXml("s");
  for (const char c : ctl_xml) {
    const auto u = static_cast<unsigned char>(c);
    EXPECT_TRUE(u >= 0x20 || c == '\n') << "raw control character " << int{u};
  }
  elements.clear();
  ASSERT_TRUE(ParseXml(ctl_xml, &elements, &error)) << error << "\n" << ctl_xml;
  EXPECT_EQ(Elements(elements, "testcase").at(0).attributes.at("name"),
            "bell\\x01 esc\\x1B&#9;line&#10;next&#13;");
  EXPECT_EQ(Elements(elements, "failure").at(0).attributes.at("message"), "nul\\x00byte");

  // Without failures and without a campaign.
  ValidationSummary ok;
  ok.runs.resize(2);
  ok.runs[0].with_reconfiguration.name = "one";
  ok.runs[1].with_reconfiguration.name = "two";
  elements.clear();
  ASSERT_TRUE(ParseXml(ok.JUnitXml("s"), &elements, &error)) << error;
  EXPECT_EQ(elements[0].attributes["tests"], "2");
  EXPECT_EQ(elements[0].attributes["failures"], "0");
  EXPECT_TRUE(Elements(elements, "failure").empty());
}

TEST_F(SpecTest, RunValidationPassesAndFailsByItsCriteria) {
  nlohmann::ordered_json j = Spec();
  j["runs"].push_back({{"scenario", "models/scenarios/fdi/fdi-stuck-at-minimum.json"},
                       {"expect", "stuck_at_maximum"}});  // wrong on purpose
  j["false_alarm_campaign"] = {{"scenario", "models/scenarios/fdi/fdi-no-fault.json"},
                               {"min_hours", 1}};
  const ValidationSpec spec = LoadValidationSpec(Write("spec.json", j));
  const ValidationSummary sum = RunValidation(spec, TheFdi().factory);
  ASSERT_EQ(sum.runs.size(), 3u);
  EXPECT_TRUE(sum.runs[0].failures.empty());
  EXPECT_TRUE(sum.runs[1].failures.empty());
  ASSERT_EQ(sum.runs[2].failures.size(), 1u);
  EXPECT_EQ(sum.runs[2].failures[0], "alarm stuck_at_minimum, expected stuck_at_maximum");
  EXPECT_TRUE(sum.campaign_run);
  EXPECT_TRUE(sum.campaign_failures.empty());
  EXPECT_FALSE(sum.passed);
  EXPECT_EQ(sum.failures, 1);
  EXPECT_EQ(sum.runs[1].trace.columns, FdiTraceColumns());
  EXPECT_GT(sum.runs[1].without_reconfiguration.iae_h3_cm_s,
            sum.runs[1].with_reconfiguration.iae_h3_cm_s);
  EXPECT_NE(sum.Table().find("| fdi-stuck-at-maximum |"), std::string::npos);

  std::vector<XmlElement> elements;
  std::string error;
  ASSERT_TRUE(ParseXml(sum.JUnitXml("anfis.validate"), &elements, &error)) << error;
  EXPECT_EQ(elements[0].attributes["tests"], "4");
  EXPECT_EQ(elements[0].attributes["failures"], "1");
  EXPECT_EQ(Elements(elements, "testcase").size(), 4u);
  EXPECT_EQ(Elements(elements, "failure").size(), 1u);
}

// ---- Calibration.
FdiConfig WithSettings(const std::function<void(nlohmann::json*)>& edit) {
  FdiConfig c = TheFdi().config;
  edit(&c.calibration["settings"]);
  return c;
}

Error SettingsError(const FdiConfig& c) {
  try {
    FdiCalibrationSettings::FromConfig(c);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return Error("", "");
}

TEST(FdiCalibrationTest, SettingsFromTheCommittedConfig) {
  const FdiCalibrationSettings s = FdiCalibrationSettings::FromConfig(TheFdi().config);
  EXPECT_FALSE(s.fault_free.empty());
  EXPECT_EQ(s.fault_free.size(), s.fault_free_paths.size());
  EXPECT_EQ(s.perturbed.size(), s.perturbed_paths.size());
  ASSERT_FALSE(s.faults.empty());
  for (const CalibrationFaultRun& f : s.faults) EXPECT_NE(f.fault, ActuatorFault::kNone);
  EXPECT_GE(s.detection_margin, 1);
  EXPECT_EQ(s.ToJson(), TheFdi().config.calibration["settings"]);
}

TEST(FdiCalibrationTest, SettingsErrors) {
  FdiConfig none = TheFdi().config;
  none.calibration = nlohmann::json::object();
  const Error e = SettingsError(none);
  EXPECT_NE(e.where().find("models/fdi.json: /calibration"), std::string::npos) << e.what();
  EXPECT_NE(e.where().find("/settings"), std::string::npos) << e.what();

  for (const char* margin : {"detection_margin", "sensor_margin", "mmo_margin"}) {
    const Error m =
        SettingsError(WithSettings([margin](nlohmann::json* j) { (*j)[margin] = 0.99; }));
    EXPECT_NE(m.where().find("/settings"), std::string::npos) << m.what();
    EXPECT_NE(m.what_only().find("margins must be >= 1"), std::string::npos) << m.what();
  }
  const Error window =
      SettingsError(WithSettings([](nlohmann::json* j) { (*j)["mmo_window_s"] = 0; }));
  EXPECT_NE(window.where().find("/settings/mmo_window_s"), std::string::npos) << window.what();
  const Error window_c =
      SettingsError(WithSettings([](nlohmann::json* j) { (*j)["mmo_window_c_s"] = -1; }));
  EXPECT_NE(window_c.where().find("/settings/mmo_window_c_s"), std::string::npos)
      << window_c.what();
  const Error empty = SettingsError(
      WithSettings([](nlohmann::json* j) { (*j)["fault_free"] = nlohmann::json::array(); }));
  EXPECT_NE(empty.where().find("/settings/fault_free"), std::string::npos) << empty.what();
  const Error missing = SettingsError(
      WithSettings([](nlohmann::json* j) { (*j)["faults"][0]["scenario"] = "models/none.json"; }));
  EXPECT_NE(missing.where().find("/settings/faults/0/scenario: models/none.json"),
            std::string::npos)
      << missing.what();
  const Error unknown = SettingsError(WithSettings([](nlohmann::json* j) { (*j)["margin"] = 2; }));
  EXPECT_NE(unknown.where().find("/settings/margin"), std::string::npos) << unknown.what();
}

const char* const kLetters[4] = {"A", "B", "C", "U"};

// The calibration rule of the free-run form (the one-step forms' rule: the test after next).
TEST(FdiCalibrationTest, DeterministicFollowsItsRuleAndReproducesTheCommittedFile) {
  const FdiConfig& start = TheFdi().free_run;
  const FdiCalibrationSettings settings = FdiCalibrationSettings::FromConfig(start);
  const FdiCalibrationSummary first = CalibrateFdi(start, settings, TheFdi().factory);
  const FdiCalibrationSummary second = CalibrateFdi(start, settings, TheFdi().factory);
  const std::string text = DumpJson(FdiConfigJson(first.config));
  EXPECT_EQ(DumpJson(FdiConfigJson(second.config)), text);
  // What was calibrated must load again.
  const FdiConfig reloaded = ParseFdiConfig(text, "calibrated.json");
  EXPECT_EQ(DumpJson(FdiConfigJson(reloaded)), text);

  const runtime::FdiParameters<double>& p = first.config.params;
  const nlohmann::json& measured = first.config.calibration["measured"];
  EXPECT_EQ(measured, first.figures);
  EXPECT_EQ(first.config.calibration["settings"], settings.ToJson());
  // Detection: detection_margin x the fault-free maximum.
  const double max_detection = measured["fault_free_max_detection"];
  EXPECT_GT(max_detection, 0);
  EXPECT_DOUBLE_EQ(p.actuator.eta_a_threshold, settings.detection_margin * max_detection);
  // Sensors, eq. (18): sensor_margin^2 x the largest of each decision function.
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < 3; ++m) {
      const double largest = measured["fault_free_max_sensor_eta"][i][m];
      EXPECT_DOUBLE_EQ(p.sensor_alarms.threshold[i][m],
                       std::max(settings.sensor_margin * settings.sensor_margin * largest, 1e-6))
          << i << m;
    }
  }
  // MMOs, eq. (22): the largest error of the matching model over the fault runs, per MMO.
  const nlohmann::json& runs = measured["fault_runs"];
  ASSERT_EQ(runs.size(), settings.faults.size());
  double match[3][3] = {};
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::string letter = runs[r]["matching_model"];
    const int m = static_cast<int>(std::find(kLetters, kLetters + 3, letter) - kLetters);
    ASSERT_LT(m, 3) << letter;
    for (int i = 0; i < 3; ++i) {
      match[i][m] = std::max(match[i][m], static_cast<double>(runs[r]["max_matching_error_cm"][i]));
    }
    // F_ACT after the fault of the scenario.
    double fault_at = -1;
    for (const plant::ScenarioEvent& e : settings.faults[r].scenario.events) {
      if (e.type == plant::EventType::kValveFault && fault_at < 0) fault_at = e.t_s;
    }
    EXPECT_GE(static_cast<double>(runs[r]["f_act_s"]), fault_at) << r;
  }
  const runtime::MmoThresholds<double>* g = p.mmo_thresholds;
  for (int i = 0; i < 3; ++i) {
    const double gamma[4] = {g[i].gamma_a, g[i].gamma_b, g[i].gamma_c, g[i].gamma_u};
    for (int m = 0; m < 4; ++m) {
      const double largest = measured["max_matching_mmo_error_cm"][i][m];
      if (m < 3) {
        EXPECT_EQ(largest, match[i][m]) << i << m;
      }
      EXPECT_DOUBLE_EQ(gamma[m], std::max(settings.mmo_margin * largest, 0.05)) << i << m;
    }
  }
  // The configuration's own switches are kept.
  EXPECT_EQ(p.mmo_rewind_samples, start.params.mmo_rewind_samples);
  EXPECT_EQ(p.detection, start.params.detection);
  EXPECT_EQ(p.u2_held_pct, start.params.u2_held_pct);

  // With the calibrated thresholds the fault-free calibration runs stay quiet.
  const HostFactory calibrated(&TheFdi().set, first.config);
  for (const plant::Scenario& s : settings.fault_free) {
    SCOPED_TRACE(s.name);
    const std::unique_ptr<LoopFdi> fdi = calibrated.Make(true);
    const FdiRunSummary sum = RunFdiScenario(s, fdi.get());
    EXPECT_EQ(sum.detection_s, -1);
    EXPECT_EQ(sum.alarm, ActuatorFault::kNone);
    EXPECT_EQ(sum.sensor_alarm, -1);
  }

  // `anfis calibrate` wrote the committed file: it is the fixed point of its own settings.
  EXPECT_EQ(text, ReadFile("models/fdi-variants/free-run.json"))
      << "stale: run anfis calibrate --fdi models/fdi-variants/free-run.json";
}

// The committed FDI and its variants (models/fdi-variants/, measured in docs/fdi.md) are what
// `anfis calibrate` writes from their own settings.
// Scenario `index` of the default campaign, run by the committed FDI with its one-step MMO
// settings changed by `change`.
FdiRunSummary RunCampaignScenarioWith(
    std::uint64_t index, const std::function<void(runtime::OneStepMmoConfig<double>*)>& change) {
  const CampaignSpec spec = LoadCampaignSpec("models/campaigns/default.json");
  const plant::Scenario s = BuildCampaignScenario(spec, DrawCampaignScenario(spec, index));
  FdiConfig c = TheFdi().config;
  change(&c.params.one_step_mmo);
  const HostFactory factory(&TheFdi().set, c);
  const std::unique_ptr<LoopFdi> fdi = factory.Make(true);
  return RunFdiScenario(s, fdi.get(), FdiRunOptions{});
}

// Scenario 17 of the default campaign (a valve stuck open at 394 s on a rig with 0.073 cm of
// sensor noise): at F_ACT, three samples after the onset, the detector's knee lies ten samples
// before the onset, and B's path, replayed from there, starts above its threshold and never
// recovers (the sensor alarm on L1 follows a minute later). Re-estimating the change time on the
// samples after F_ACT (refine_samples) restarts the paths from the onset, and B is named.
TEST(FdiOneStepTest, RefiningTheChangeTimeNamesAStuckOpenValveTheFirstKneeMissed) {
  const std::uint32_t committed = TheFdi().config.params.one_step_mmo.refine_samples;
  ASSERT_GT(committed, 0u);
  for (const std::uint32_t refine : {0u, committed}) {
    SCOPED_TRACE("refine_samples " + std::to_string(refine));
    const FdiRunSummary sum =
        RunCampaignScenarioWith(17, [&](auto* m) { m->refine_samples = refine; });
    ASSERT_GT(sum.detection_s, 394.0);
    if (refine == 0) {
      EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kNone);
      EXPECT_EQ(sum.sensor_alarm, 0);
    } else {
      EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kStuckAtMaximum);
      EXPECT_LE(sum.alarm_s, 394.0 + 15.0);
      EXPECT_EQ(sum.sensor_alarm, -1);
    }
  }
}

// Scenario 1331 of the default campaign: the u1 loop is lost at 334 s while F_ACT is still up
// from a set point step 86 s before, so the one-step paths were already running from that change.
// The loss restarts them from itself (the change is known), and the controller failure is named.
TEST(FdiOneStepTest, ALoopLostWhileThePathsRunRestartsThemFromTheLoss) {
  const CampaignSpec spec = LoadCampaignSpec("models/campaigns/default.json");
  const plant::Scenario s = BuildCampaignScenario(spec, DrawCampaignScenario(spec, 1331));
  const FdiConfig& variant = TheFdi().config;
  const HostFactory factory(&TheFdi().set, variant);
  const std::unique_ptr<LoopFdi> fdi = factory.Make(true);
  const FdiRunSummary sum = RunFdiScenario(s, fdi.get(), FdiRunOptions{});
  ASSERT_GE(sum.detection_s, 0.0);
  EXPECT_LT(sum.detection_s, 334.0);  // F_ACT from before the fault
  EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kControllerFailure);
  EXPECT_LE(sum.alarm_s, 334.0 + 10.0);
}

// Scenario 137 of the default campaign: a set point step at 291 s leaves F_ACT up, the paths run
// from a change at 382 s, and the valve sticks open at 411 s while the detector has been quiet
// for 29 samples only. With a whole window (30) of quiet needed for a restart the fault is tested
// against the old paths, B is never named and the rising h1 ends in an L1 sensor alarm; with the
// committed restart_quiet_samples (20) the paths restart at the fault and B is named.
TEST(FdiOneStepTest, ARiseAfterAShortQuietSpellRestartsThePaths) {
  const FdiConfig& committed = TheFdi().config;
  ASSERT_GT(committed.params.one_step_mmo.restart_quiet_samples, 0u);
  ASSERT_LT(committed.params.one_step_mmo.restart_quiet_samples,
            committed.params.one_step.window_samples);
  for (const std::uint32_t quiet : {0u, committed.params.one_step_mmo.restart_quiet_samples}) {
    SCOPED_TRACE("restart_quiet_samples " + std::to_string(quiet));
    const FdiRunSummary sum =
        RunCampaignScenarioWith(137, [&](auto* m) { m->restart_quiet_samples = quiet; });
    ASSERT_LT(sum.detection_s, 411.0);  // F_ACT from before the fault
    if (quiet == 0) {
      EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kNone);
      EXPECT_EQ(sum.sensor_alarm, 0);
    } else {
      EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kStuckAtMaximum);
      EXPECT_LE(sum.alarm_s, 411.0 + 10.0);
      EXPECT_EQ(sum.sensor_alarm, -1);
    }
  }
}

// Scenario 344 of the default campaign: a tank-1 drain opens at 494 s, F_ACT rises at 500 s and
// the paths run from the drain; the valve sticks closed at 531 s while the detector stays above
// its threshold, so no quiet spell restarts them, and every valve hypothesis is out along them
// (the loop's compensation of the drain is no closed, open or frozen valve). Without
// restart_later_knee_samples no valve fault is named until the paths reach their horizon, when
// the command has saturated and the onset lies before the new paths; with the committed
// setting the detector's later knee restarts the paths near the fault and A is named.
TEST(FdiOneStepTest, ALaterKneeRestartsPathsEveryHypothesisLeft) {
  const std::uint32_t committed = TheFdi().config.params.one_step_mmo.restart_later_knee_samples;
  ASSERT_GT(committed, 0u);
  for (const std::uint32_t k : {0u, committed}) {
    SCOPED_TRACE("restart_later_knee_samples " + std::to_string(k));
    const FdiRunSummary sum =
        RunCampaignScenarioWith(344, [&](auto* m) { m->restart_later_knee_samples = k; });
    ASSERT_LT(sum.detection_s, 531.0);  // F_ACT from before the fault
    if (k == 0) {
      EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kNone);
    } else {
      EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kStuckAtMinimum);
      EXPECT_LE(sum.alarm_s, 531.0 + 40.0);  // 563 s; the horizon restart comes at about 615 s
    }
    EXPECT_EQ(sum.false_alarms, 0);
  }
}

// Scenario 749 of the default campaign: L1's reading freezes at 363 s. The frozen-reading test
// names L1 after frozen_samples samples; the reading carries nothing from then on, every MMO on
// tank 1 reads it, so no valve fault is named (before the test and the exclusion of a frozen
// sensor, a stuck at last position alarm followed at 589 s).
TEST(FdiOneStepTest, AFrozenL1ReadingIsNamedAndNoValveAlarmFollows) {
  const CampaignSpec spec = LoadCampaignSpec("models/campaigns/default.json");
  const plant::Scenario s = BuildCampaignScenario(spec, DrawCampaignScenario(spec, 749));
  const FdiConfig& committed = TheFdi().config;
  const std::uint32_t n = committed.params.sensor_alarms.frozen_samples;
  ASSERT_GT(n, 0u);
  ASSERT_TRUE(committed.params.exclude_failed_sensor);
  const HostFactory factory(&TheFdi().set, committed);
  const std::unique_ptr<LoopFdi> fdi = factory.Make(true);
  const FdiRunSummary sum = RunFdiScenario(s, fdi.get(), FdiRunOptions{});
  EXPECT_EQ(sum.sensor_alarm, 0);
  EXPECT_LE(sum.sensor_alarm_s, 363.0 + n);
  EXPECT_EQ(sum.alarm, runtime::ActuatorFault::kNone)
      << validation::ActuatorFaultName(sum.alarm) << " at " << sum.alarm_s;
}

TEST(FdiCalibrationTest, TheCommittedVariantsAreFixedPointsOfTheCalibration) {
  std::vector<fs::path> files = {"models/fdi.json"};
  for (const fs::directory_entry& e : fs::directory_iterator("models/fdi-variants")) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const FdiConfig start = LoadFdiConfig(f.string());
    const FdiCalibrationSummary cal =
        CalibrateFdi(start, FdiCalibrationSettings::FromConfig(start), TheFdi().factory);
    EXPECT_EQ(DumpJson(FdiConfigJson(cal.config)), ReadFile(f.string()))
        << "stale: run anfis calibrate --fdi " << f.string();
  }
  EXPECT_EQ(files.size(), 6u);
}

// The one-step forms (docs/fdi.md, "At the noise limit: the one-step forms"): the
// calibration fits the one-step noise (the 0.05 cm sensor noise of two readings, sqrt(2) x 0.05,
// plus a small model drift), sets the detection threshold from the stated false-alarm
// probability alone, and the calibrated FDI, started from the free-run variant with the one-step
// forms switched on, detects and identifies each paper fault sooner than the free-run form.
TEST(FdiCalibrationTest, OneStepFormsFollowTheStatedRateAndIdentifyEachFault) {
  FdiConfig start = TheFdi().free_run;
  start.params.detection = runtime::DetectionFunction::kOneStep;
  start.params.actuator.persistence = 1;
  start.params.one_step.window_samples = 30;
  start.params.mmo_form = runtime::MmoForm::kOneStep;
  start.calibration["settings"]["mmo_window_s"] = 5.0;
  const FdiCalibrationSettings settings = FdiCalibrationSettings::FromConfig(start);
  const FdiCalibrationSummary cal = CalibrateFdi(start, settings, TheFdi().factory);
  const runtime::FdiParameters<double>& p = cal.config.params;
  EXPECT_GT(p.one_step.noise_cm, 0.06);
  EXPECT_LT(p.one_step.noise_cm, 0.08);
  EXPECT_GT(p.one_step.drift_cm, 0.0);
  EXPECT_LT(p.one_step.drift_cm, 0.01);
  // 2 (1 - Phi(z)) = 1e-7.
  EXPECT_NEAR(std::erfc(p.actuator.eta_a_threshold / std::sqrt(2.0)),
              settings.detection_false_alarm_probability, 1e-12);
  EXPECT_NEAR(p.actuator.eta_a_threshold, 5.327, 0.001);
  EXPECT_EQ(cal.config.calibration["measured"]["one_step_rms_cm"].size(),
            p.one_step.window_samples);

  const HostFactory one_step(&TheFdi().set, cal.config);
  const ActuatorFault expected[] = {ActuatorFault::kStuckAtMinimum, ActuatorFault::kStuckAtMaximum,
                                    ActuatorFault::kStuckAtLastPosition,
                                    ActuatorFault::kControllerFailure};
  for (std::size_t r = 0; r < std::size(kFaultScenarios); ++r) {
    SCOPED_TRACE(kFaultScenarios[r]);
    const plant::Scenario s = plant::LoadScenario(kFaultScenarios[r]);
    const FdiRunSummary fast = RunFdiScenario(s, one_step.Make(true).get());
    const FdiRunSummary paper = RunFdiScenario(s, TheFdi().free_run_factory.Make(true).get());
    EXPECT_EQ(fast.alarm, expected[r]);
    EXPECT_EQ(fast.false_alarms, 0);
    ASSERT_GT(fast.alarm_s, 0);
    if (expected[r] == ActuatorFault::kControllerFailure) {
      // Both detect the lost loop by its current; the alarm within the spec's bound (8 s).
      EXPECT_EQ(fast.detection_s, paper.detection_s);
      EXPECT_LE(fast.alarm_s - fast.fault_at_s, 8.0);
    } else {
      EXPECT_LT(fast.detection_s, paper.detection_s);
      EXPECT_LT(fast.alarm_s, paper.alarm_s);
    }
  }
}

// The A/B detectability condition (ab_min_move_pct): a stuck valve moves the loop's command away
// from its position, so the paper's stuck-at-minimum and stuck-at-maximum runs are named by the
// committed one-step variant (15 %) and still with the condition at 60 %, but then only once the
// command has moved that far: later.
TEST(FdiCalibrationTest, TheABDetectabilityConditionHoldsAAndBBackNearTheirPositions) {
  FdiConfig config = LoadFdiConfig("models/fdi-variants/one-step.json");
  ASSERT_EQ(config.params.ab_min_move_pct, 15.0);
  const ActuatorFault expected[] = {ActuatorFault::kStuckAtMinimum, ActuatorFault::kStuckAtMaximum};
  double alarm_s[2][2] = {};
  for (int c = 0; c < 2; ++c) {
    config.params.ab_min_move_pct = c == 0 ? 15.0 : 60.0;
    const HostFactory factory(&TheFdi().set, config);
    for (std::size_t r = 0; r < 2; ++r) {
      SCOPED_TRACE(std::string(kFaultScenarios[r]) + " at " +
                   std::to_string(config.params.ab_min_move_pct) + " %");
      const FdiRunSummary run =
          RunFdiScenario(plant::LoadScenario(kFaultScenarios[r]), factory.Make(true).get());
      EXPECT_EQ(run.alarm, expected[r]);
      EXPECT_EQ(run.false_alarms, 0);
      alarm_s[c][r] = run.alarm_s;
    }
  }
  EXPECT_GT(alarm_s[1][0], alarm_s[0][0]);  // u1 must first climb to 60 %
  EXPECT_GE(alarm_s[1][1], alarm_s[0][1]);
}

}  // namespace
}  // namespace anfis::validation
