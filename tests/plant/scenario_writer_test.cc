// The scenario writer: every committed scenario, written and read back, is the same scenario
// field by field and runs to the same trace bit for bit; every event type (the drift fault too),
// every field and awkward doubles survive the round trip; the text is deterministic; what the
// format cannot say is refused and never half written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/plant/scenario.h"
#include "support/scratch_dir.h"

namespace anfis::plant {
namespace {

using Json = nlohmann::ordered_json;

// Doubles must come back with the same bits, not merely compare equal (0.0 vs -0.0).
std::uint64_t Bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

#define EXPECT_SAME_DOUBLE(a, b) EXPECT_EQ(Bits(a), Bits(b)) << #a << " = " << (a) << " vs " << (b)

void ExpectSamePlant(const PlantParameters& a, const PlantParameters& b) {
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("tank " + std::to_string(i));
    EXPECT_SAME_DOUBLE(a.tank_area_cm2[i], b.tank_area_cm2[i]);
    EXPECT_SAME_DOUBLE(a.drain_area_cm2[i], b.drain_area_cm2[i]);
    EXPECT_SAME_DOUBLE(a.drain_ratio[i], b.drain_ratio[i]);
  }
  EXPECT_SAME_DOUBLE(a.tank_height_cm, b.tank_height_cm);
  EXPECT_SAME_DOUBLE(a.a12_cm2, b.a12_cm2);
  EXPECT_SAME_DOUBLE(a.a23_cm2, b.a23_cm2);
  EXPECT_SAME_DOUBLE(a.a3_cm2, b.a3_cm2);
  EXPECT_SAME_DOUBLE(a.beta12, b.beta12);
  EXPECT_SAME_DOUBLE(a.beta23, b.beta23);
  EXPECT_SAME_DOUBLE(a.beta3, b.beta3);
  EXPECT_SAME_DOUBLE(a.k1_cm3_per_pct_s, b.k1_cm3_per_pct_s);
  EXPECT_SAME_DOUBLE(a.k2_cm3_per_pct_s, b.k2_cm3_per_pct_s);
  EXPECT_SAME_DOUBLE(a.gravity_cm_s2, b.gravity_cm_s2);
}

void ExpectSameGains(const GainSpec& a, const GainSpec& b) {
  EXPECT_EQ(a.source, b.source);
  for (int i = 0; i < 3; ++i) EXPECT_SAME_DOUBLE(a.gains.k[i], b.gains.k[i]);
  EXPECT_SAME_DOUBLE(a.gains.k_i, b.gains.k_i);
}

void ExpectSamePoles(const std::vector<std::complex<double>>& a,
                     const std::vector<std::complex<double>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_SAME_DOUBLE(a[i].real(), b[i].real());
    EXPECT_EQ(a[i].imag(), b[i].imag());  // a real pole's +0 or -0 imaginary part reads as +0
  }
}

// The design options the scenario carries (the run sets `input` and `sample_time_s` itself).
void ExpectSameDesign(const ControlDesignOptions& a, const ControlDesignOptions& b) {
  ExpectSamePoles(a.poles_per_s, b.poles_per_s);
  ExpectSamePoles(a.dominant_poles_per_s, b.dominant_poles_per_s);
  EXPECT_EQ(a.discrete, b.discrete);
  EXPECT_SAME_DOUBLE(a.min_head_cm, b.min_head_cm);
}

void ExpectSameEvent(const ScenarioEvent& a, const ScenarioEvent& b) {
  EXPECT_SAME_DOUBLE(a.t_s, b.t_s);
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.valve_fault, b.valve_fault);
  EXPECT_EQ(a.sensor_fault, b.sensor_fault);
  EXPECT_EQ(a.index, b.index);
  EXPECT_SAME_DOUBLE(a.bias_cm, b.bias_cm);
  EXPECT_SAME_DOUBLE(a.rate_cm_s, b.rate_cm_s);
  EXPECT_EQ(a.on, b.on);
  EXPECT_SAME_DOUBLE(a.q_cm3_s, b.q_cm3_s);
}

// Every field but `source` (where it was read from) and `plant_file` (the writer inlines the
// plant; the parameters themselves are compared).
void ExpectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_SAME_DOUBLE(a.duration_s, b.duration_s);
  EXPECT_SAME_DOUBLE(a.sim.sample_time_s, b.sim.sample_time_s);
  EXPECT_EQ(a.sim.substeps, b.sim.substeps);
  EXPECT_SAME_DOUBLE(a.sim.cv1.lag_time_constant_s, b.sim.cv1.lag_time_constant_s);
  EXPECT_SAME_DOUBLE(a.sim.cv2.lag_time_constant_s, b.sim.cv2.lag_time_constant_s);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("sensor " + std::to_string(i));
    const SensorOptions &x = a.sim.sensors[i], &y = b.sim.sensors[i];
    EXPECT_SAME_DOUBLE(x.noise_std_cm, y.noise_std_cm);
    EXPECT_SAME_DOUBLE(x.bias_cm, y.bias_cm);
    EXPECT_EQ(x.quantize, y.quantize);
    EXPECT_EQ(x.adc_bits, y.adc_bits);
    EXPECT_SAME_DOUBLE(x.span_cm, y.span_cm);
  }
  EXPECT_EQ(a.sim.seed, b.sim.seed);
  ExpectSamePlant(a.plant, b.plant);
  EXPECT_EQ(a.initial.steady_state, b.initial.steady_state);
  for (int i = 0; i < 3; ++i) EXPECT_SAME_DOUBLE(a.initial.levels_cm[i], b.initial.levels_cm[i]);
  EXPECT_SAME_DOUBLE(a.initial.u1_pct, b.initial.u1_pct);

  const ControlSpec &c = a.control, &d = b.control;
  EXPECT_EQ(c.mode, d.mode);
  ASSERT_EQ(c.set_points.size(), d.set_points.size());
  for (std::size_t i = 0; i < c.set_points.size(); ++i) {
    EXPECT_SAME_DOUBLE(c.set_points[i].t_s, d.set_points[i].t_s);
    EXPECT_SAME_DOUBLE(c.set_points[i].h3_cm, d.set_points[i].h3_cm);
  }
  EXPECT_SAME_DOUBLE(c.u2_held_pct, d.u2_held_pct);
  {
    SCOPED_TRACE("u1 loop");
    ExpectSameGains(c.u1_gains, d.u1_gains);
    ExpectSameDesign(c.u1_design, d.u1_design);
  }
  {
    SCOPED_TRACE("u2 loop");
    ExpectSameGains(c.u2_gains, d.u2_gains);
    ExpectSameDesign(c.u2_design, d.u2_design);
  }
  EXPECT_SAME_DOUBLE(c.tracking_time_s, d.tracking_time_s);
  ASSERT_EQ(c.open_loop.size(), d.open_loop.size());
  for (std::size_t i = 0; i < c.open_loop.size(); ++i) {
    EXPECT_SAME_DOUBLE(c.open_loop[i].t_s, d.open_loop[i].t_s);
    EXPECT_SAME_DOUBLE(c.open_loop[i].u1_pct, d.open_loop[i].u1_pct);
    EXPECT_SAME_DOUBLE(c.open_loop[i].u2_pct, d.open_loop[i].u2_pct);
  }

  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    SCOPED_TRACE("event " + std::to_string(i));
    ExpectSameEvent(a.events[i], b.events[i]);
  }
  EXPECT_SAME_DOUBLE(a.iae_from_s, b.iae_from_s);
  EXPECT_EQ(a.stop_on_overflow, b.stop_on_overflow);
}

// Both run to the same trace, bit for bit, and the same summary figures.
void ExpectSameRun(const Scenario& a, const Scenario& b) {
  ScenarioSummary sa, sb;
  const Log la = RunScenario(a, &sa);
  const Log lb = RunScenario(b, &sb);
  EXPECT_EQ(la.columns, lb.columns);
  EXPECT_TRUE(la.values == lb.values) << "the traces differ";
  EXPECT_EQ(sa.samples, sb.samples);
  EXPECT_SAME_DOUBLE(sa.iae_h3_cm_s, sb.iae_h3_cm_s);
  EXPECT_SAME_DOUBLE(sa.total_spill_cm3, sb.total_spill_cm3);
  EXPECT_SAME_DOUBLE(sa.reconfigured_at_s, sb.reconfigured_at_s);
  for (int i = 0; i < 3; ++i) EXPECT_SAME_DOUBLE(sa.u1_gains.k[i], sb.u1_gains.k[i]);
  EXPECT_SAME_DOUBLE(sa.u1_gains.k_i, sb.u1_gains.k_i);
  EXPECT_EQ(sa.BriefReport(), sb.BriefReport());
}

std::string Text(const Scenario& s) { return DumpJson(ScenarioToJson(s)); }

Scenario ReadBack(const std::string& text) {
  return ParseScenario(JsonCursor::Parse(text, "written.json"));
}

class ScenarioWriterTest : public test::ScratchDirTest {
 protected:
  ScenarioWriterTest() : test::ScratchDirTest("anfis_scenario_writer_test_") {}
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
};

std::vector<std::string> CommittedScenarios() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::recursive_directory_iterator("models/scenarios")) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") {
      paths.push_back(entry.path().generic_string());
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST_F(ScenarioWriterTest, EveryCommittedScenarioReadsBackTheSameAndRunsTheSame) {
  const std::vector<std::string> paths = CommittedScenarios();
  ASSERT_GE(paths.size(), 30u);  // the top folder and fdi/, heldout/, validation/
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    const Scenario s = LoadScenario(path);
    const std::string file = Path("scenario.json");
    WriteScenarioFile(file, s);
    const std::string text = ReadFile(file);
    EXPECT_EQ(text, Text(s));
    const Scenario back = LoadScenario(file);
    EXPECT_EQ(back.source, file);
    EXPECT_TRUE(back.plant_file.empty());  // written inline
    ExpectSameScenario(s, back);
    EXPECT_EQ(Text(back), text);  // writing what was read back changes nothing
    ExpectSameRun(s, back);
  }
}

// A closed-loop scenario with a value in every field and every kind of event.
Scenario EveryField() {
  Scenario s;
  s.name = "every-field";
  s.description = "all of it: \"quoted\", tab\t, unicode \u00b0C";  // UTF-8 text
  s.duration_s = 400;
  s.sim.sample_time_s = 0.5;
  s.sim.substeps = 4;
  s.sim.seed = 9007199254740991ULL;  // the largest the reader takes
  s.sim.cv1.lag_time_constant_s = 2.5;
  s.sim.cv2.lag_time_constant_s = 1.0 / 3;
  s.sim.sensors[0].noise_std_cm = 0.05;
  s.sim.sensors[1].bias_cm = -0.2;
  s.sim.sensors[2].quantize = true;
  s.sim.sensors[2].adc_bits = 10;
  s.sim.sensors[2].span_cm = 58.5;
  s.plant.tank_area_cm2 = {600.25, 615.7522, 630};
  s.plant.k1_cm3_per_pct_s = 1.4;
  s.plant.drain_ratio = {0.1, 0.2, 0.05};
  s.initial.steady_state = false;
  s.initial.levels_cm = {30.5, 25.125, 19.75};
  s.initial.u1_pct = 41.2;
  s.control.set_points = {{0, 20}, {120, 22.5}, {250.5, 18}};
  s.control.u2_held_pct = 12.5;
  s.control.u1_gains.source = GainSource::kExplicit;
  s.control.u1_gains.gains = {{3.7707, 3.5659, 3.1659}, 0.2};
  s.control.u2_gains.source = GainSource::kPaper;
  s.control.u1_design.poles_per_s = {-0.05, -0.06, {-0.02, 0.01}, {-0.02, -0.01}};
  s.control.u2_design.poles_per_s = {{-0.03, 0.02}, {-0.03, -0.02}, -0.1, -0.2};
  s.control.u1_design.discrete = s.control.u2_design.discrete = false;
  s.control.tracking_time_s = 20;
  auto event = [&](double t_s, EventType type) {
    ScenarioEvent e;
    e.t_s = t_s;
    e.type = type;
    s.events.push_back(e);
    return &s.events.back();
  };
  event(10, EventType::kDrain)->index = 1;
  ScenarioEvent* e = event(20, EventType::kDrain);
  e->index = 1;
  e->on = false;
  e = event(30, EventType::kInflow);
  e->index = 2;
  e->q_cm3_s = 12.5;
  event(40, EventType::kInflow)->index = 2;  // 0 cm^3/s: off
  for (SensorFault f :
       {SensorFault::kBias, SensorFault::kDrift, SensorFault::kStuck, SensorFault::kNone}) {
    e = event(50, EventType::kSensorFault);
    e->sensor_fault = f;
    e->index = f == SensorFault::kStuck ? 2 : 0;
    if (f == SensorFault::kBias) e->bias_cm = 0.75;
    if (f == SensorFault::kDrift) e->rate_cm_s = 0.01;
  }
  e = event(60, EventType::kSensorFault);
  e->sensor_fault = SensorFault::kDrift;
  e->index = 1;
  e->rate_cm_s = -0.0125;
  event(70, EventType::kInterlock)->on = true;
  event(71, EventType::kInterlock)->on = false;
  for (ValveFault f : {ValveFault::kNone, ValveFault::kStuckAtMinimum, ValveFault::kStuckAtMaximum,
                       ValveFault::kStuckAtLastPosition, ValveFault::kControllerFailure}) {
    event(80 + ValveFaultCode(f), EventType::kValveFault)->valve_fault = f;  // 80 .. 84 s
  }
  event(150.5, EventType::kValveFault)->valve_fault = ValveFault::kStuckAtMaximum;
  event(160, EventType::kReconfigure);
  s.iae_from_s = 100;
  s.stop_on_overflow = true;
  return s;
}

Json Parsed(const std::string& text) { return Json::parse(text); }

TEST(ScenarioWriter, EveryFieldAndEveryEventTypeReadBackTheSameAndRunTheSame) {
  const Scenario s = EveryField();
  std::string why;
  ASSERT_TRUE(s.IsValid(&why)) << why;
  const std::string text = Text(s);
  const Scenario back = ReadBack(text);
  ExpectSameScenario(s, back);
  ExpectSameRun(s, back);

  const Json j = ScenarioToJson(s);
  EXPECT_EQ(j["schema"], "anfis.scenario/1");
  EXPECT_EQ(j["plant"]["schema"], "anfis.plant/1");  // inline, self-contained
  EXPECT_EQ(j["plant"], PlantParametersToJson(s.plant));
  EXPECT_TRUE(j["sensors"].is_array());  // they differ
  EXPECT_EQ(j["sensors"].size(), 3u);
  EXPECT_EQ(j["initial"], Parsed(R"({"steady_state": false, "levels_cm": [30.5, 25.125, 19.75],
                                      "u1_pct": 41.2})"));
  EXPECT_EQ(j["control"]["gains"], Parsed(R"({"k": [3.7707, 3.5659, 3.1659], "k_i": 0.2})"));
  EXPECT_EQ(j["control"]["u2_gains"], "paper");
  EXPECT_EQ(j["control"]["poles_per_s"], Parsed("[-0.05, -0.06, [-0.02, 0.01], [-0.02, -0.01]]"));
  EXPECT_EQ(j["control"]["discrete_design"], false);
  EXPECT_FALSE(j["control"].contains("open_loop"));  // the reader refuses it in closed loop
  // Each event with exactly the keys of its type, in the documented form.
  const Json& ev = j["events"];
  ASSERT_EQ(ev.size(), s.events.size());
  EXPECT_EQ(ev[0], Parsed(R"({"t_s": 10.0, "type": "drain", "tank": 2, "open": true})"));
  EXPECT_EQ(ev[1], Parsed(R"({"t_s": 20.0, "type": "drain", "tank": 2, "open": false})"));
  EXPECT_EQ(ev[2], Parsed(R"({"t_s": 30.0, "type": "inflow", "tank": 3, "q_cm3_s": 12.5})"));
  EXPECT_EQ(ev[4], Parsed(R"({"t_s": 50.0, "type": "sensor_fault", "sensor": 1, "fault": "bias",
                              "bias_cm": 0.75})"));
  EXPECT_EQ(ev[5], Parsed(R"({"t_s": 50.0, "type": "sensor_fault", "sensor": 1, "fault": "drift",
                              "rate_cm_s": 0.01})"));
  EXPECT_EQ(ev[6],
            Parsed(R"({"t_s": 50.0, "type": "sensor_fault", "sensor": 3, "fault": "stuck"})"));
  EXPECT_EQ(ev[7],
            Parsed(R"({"t_s": 50.0, "type": "sensor_fault", "sensor": 1, "fault": "none"})"));
  EXPECT_EQ(ev[8], Parsed(R"({"t_s": 60.0, "type": "sensor_fault", "sensor": 2, "fault": "drift",
                              "rate_cm_s": -0.0125})"));
  EXPECT_EQ(ev[9], Parsed(R"({"t_s": 70.0, "type": "interlock", "isolate_cv1": true})"));
  EXPECT_EQ(ev[11], Parsed(R"({"t_s": 80.0, "type": "cv1_fault", "fault": "none"})"));
  EXPECT_EQ(ev[12], Parsed(R"({"t_s": 81.0, "type": "cv1_fault", "fault": "stuck_at_minimum"})"));
  EXPECT_EQ(ev[15], Parsed(R"({"t_s": 84.0, "type": "cv1_fault", "fault": "controller_failure"})"));
  EXPECT_EQ(ev.back(), Parsed(R"({"t_s": 160.0, "type": "reconfigure"})"));
}

TEST(ScenarioWriter, OpenLoopScenarioWithDefaultsReadsBackTheSameAndRunsTheSame) {
  Scenario s;
  s.name = "open";
  s.duration_s = 900;
  for (auto& o : s.sim.sensors) o.noise_std_cm = 0.1;  // all equal: one object
  s.control.mode = ControlMode::kOpenLoop;
  s.control.open_loop = {{0, 40, 10}, {300, 60, 20}, {600.5, 0, 100}};
  s.control.set_points = {{0, 21}};
  ScenarioEvent drift;
  drift.t_s = 450;
  drift.type = EventType::kSensorFault;
  drift.sensor_fault = SensorFault::kDrift;
  drift.index = 2;
  drift.rate_cm_s = 0.02;
  s.events = {drift};
  const Json j = ScenarioToJson(s);
  EXPECT_TRUE(j["sensors"].is_object());
  EXPECT_EQ(j["initial"], Parsed(R"({"steady_state": true})"));
  EXPECT_EQ(j["control"]["gains"], "designed");
  EXPECT_EQ(j["control"]["u2_gains"], "designed");
  EXPECT_FALSE(j["control"].contains("poles_per_s"));  // the design default
  EXPECT_FALSE(j["control"].contains("u2_poles_per_s"));
  EXPECT_EQ(j["control"]["open_loop"].size(), 3u);
  const Scenario back = ReadBack(Text(s));
  ExpectSameScenario(s, back);
  ExpectSameRun(s, back);

  // A paper u1 loop with a designed u2 loop: u2_gains is written, or the reader would infer
  // "paper" for it.
  Scenario p;
  p.control.u1_gains.source = GainSource::kPaper;
  const Scenario p_back = ReadBack(Text(p));
  EXPECT_EQ(p_back.control.u2_gains.source, GainSource::kDesigned);
  ExpectSameScenario(p, p_back);
}

TEST(ScenarioWriter, DoublesReadBackToTheSameBits) {
  Scenario s;
  s.duration_s = 1e6;  // a whole number of samples of 0.1 s to within the reader's tolerance
  s.sim.sample_time_s = 0.1;
  s.sim.sensors[0].noise_std_cm = 0.1 + 0.2;  // 0.30000000000000004
  s.sim.sensors[1].noise_std_cm = std::numeric_limits<double>::denorm_min();
  s.sim.sensors[2].noise_std_cm = std::numeric_limits<double>::min();
  s.sim.sensors[0].bias_cm = -0.0;
  s.sim.sensors[1].bias_cm = 1.0 / 3;
  s.sim.sensors[2].bias_cm = -std::numeric_limits<double>::max();
  s.sim.cv1.lag_time_constant_s = std::nextafter(1.0, 2.0);
  s.sim.cv2.lag_time_constant_s = 1e300;
  s.plant.tank_area_cm2 = {std::nextafter(615.7522, 0.0), 615.7522, 2.0 / 3 * 900};
  s.plant.gravity_cm_s2 = 980.665;
  s.control.set_points = {{0, std::sqrt(400.0 + 1e-9)}, {1.0 / 7, std::acos(-1.0) * 7}};
  s.control.u2_held_pct = 100.0 / 3;
  s.control.tracking_time_s = 123456789.123456789;
  s.control.u1_gains.source = GainSource::kExplicit;
  s.control.u1_gains.gains = {{std::exp(1.0), -1e-310, 1e22}, std::nextafter(0.2, 1.0)};
  s.control.u1_design.poles_per_s = {-1.0 / 3, -1e-7 / 3, {-0.1, 1.0 / 7}, {-0.1, -1.0 / 7}};
  ScenarioEvent drift;
  drift.t_s = 999999.9;
  drift.type = EventType::kSensorFault;
  drift.sensor_fault = SensorFault::kDrift;
  drift.rate_cm_s = -1e-7 / 3;
  ScenarioEvent inflow;
  inflow.t_s = 999999.9;
  inflow.type = EventType::kInflow;
  inflow.q_cm3_s = 5e-324;
  s.events = {drift, inflow};
  s.iae_from_s = 0.1 * 3;
  std::string why;
  ASSERT_TRUE(s.IsValid(&why)) << why;
  const std::string text = Text(s);
  ExpectSameScenario(s, ReadBack(text));
  // Shortest round-trip forms, not 17 digits everywhere.
  EXPECT_NE(text.find("\"noise_std_cm\": 0.30000000000000004"), std::string::npos) << text;
  EXPECT_NE(text.find("\"sample_time_s\": 0.1,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"bias_cm\": -0.0"), std::string::npos) << text;

  // Sensors that differ only in the sign of a zero are not one object.
  Scenario z;
  z.sim.sensors[1].bias_cm = -0.0;
  EXPECT_TRUE(ScenarioToJson(z)["sensors"].is_array());
  ExpectSameScenario(z, ReadBack(Text(z)));
}

TEST_F(ScenarioWriterTest, TheTextIsDeterministicIndentedAndEndsWithANewline) {
  const Scenario s = EveryField();
  const std::string text = Text(s);
  EXPECT_EQ(Text(s), text);
  const Scenario copy = s;
  EXPECT_EQ(Text(copy), text);
  const std::string a = Path("a.json"), b = Path("b.json");
  WriteScenarioFile(a, s);
  WriteScenarioFile(b, s);
  WriteScenarioFile(b, s);  // over an existing file
  EXPECT_EQ(ReadFile(a), text);
  EXPECT_EQ(ReadFile(b), text);
  EXPECT_EQ(text.rfind("{\n  \"schema\": \"anfis.scenario/1\",\n  \"name\": \"every-field\",\n", 0),
            0u)
      << text.substr(0, 80);
  ASSERT_GE(text.size(), 2u);
  EXPECT_EQ(text.substr(text.size() - 2), "}\n");
  // The written file read back and written again is the same file.
  WriteScenarioFile(b, LoadScenario(a));
  EXPECT_EQ(ReadFile(b), text);
}

TEST_F(ScenarioWriterTest, RefusesWhatTheFormatCannotSayAndLeavesTheFileAlone) {
  std::vector<std::pair<Scenario, std::string>> cases;
  Scenario s;
  s.duration_s = -1;
  cases.push_back({s, "duration_s"});  // invalid
  s = Scenario{};
  s.events.push_back(ScenarioEvent{});
  s.events.back().type = EventType::kSensorFault;
  s.events.back().sensor_fault = SensorFault::kDrift;
  s.events.back().rate_cm_s = std::numeric_limits<double>::infinity();
  cases.push_back({s, "rate_cm_s"});
  s = Scenario{};
  s.control.u2_design.min_head_cm = 0.1;
  cases.push_back({s, "min_head_cm"});
  s = Scenario{};
  s.control.u1_design.dominant_poles_per_s = {-0.02, -0.03};
  cases.push_back({s, "dominant_poles_per_s"});
  s = Scenario{};
  s.control.u2_design.discrete = false;
  cases.push_back({s, "discrete"});
  s = Scenario{};
  s.sim.substeps = 10001;
  cases.push_back({s, "substeps"});
  s = Scenario{};
  s.sim.seed = 9007199254740992ULL;
  cases.push_back({s, "seed"});
  s = Scenario{};
  s.iae_from_s = 601;
  cases.push_back({s, "iae_from_s"});

  const std::string path = Path("kept.json");
  WriteFileAtomically(path, "old\n");
  for (const auto& [scenario, what] : cases) {
    SCOPED_TRACE(what);
    try {
      ScenarioToJson(scenario);
      ADD_FAILURE() << "written";
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), "scenario scenario");
      EXPECT_NE(e.what_only().find(what), std::string::npos) << e.what_only();
    }
    try {
      WriteScenarioFile(path, scenario);
      ADD_FAILURE() << "written";
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), path);
      EXPECT_NE(e.what_only().find(what), std::string::npos) << e.what_only();
    }
    EXPECT_EQ(ReadFile(path), "old\n");
  }
  // Text that is not UTF-8 cannot be JSON.
  s = Scenario{};
  s.description = "\xff";
  EXPECT_THROW(WriteScenarioFile(path, s), Error);
  EXPECT_EQ(ReadFile(path), "old\n");
}

}  // namespace
}  // namespace anfis::plant
