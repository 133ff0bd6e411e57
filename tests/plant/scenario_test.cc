// Scenario files: parsing with defaults, every shipped scenario runs to a valid rig log, the
// trace's timing and columns, and every bad input gives an Error naming the JSON path.
#include "anfis/plant/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/plant/simulator.h"

namespace anfis::plant {
namespace {

Scenario Parse(const std::string& text) {
  return ParseScenario(JsonCursor::Parse(text, "test.json"));
}

// The smallest valid scenario, with `extra` members spliced into the root object.
std::string Minimal(const std::string& extra = "") {
  return R"({"schema": "anfis.scenario/1", "name": "t", "duration_s": 100,
             "control": {"set_points": [{"t_s": 0, "h3_cm": 20}]})" +
         (extra.empty() ? std::string() : ", " + extra) + "}";
}

double At(const Log& log, const std::string& column, double t_s) {
  return log.Column(column).at(static_cast<size_t>(std::llround(t_s / log.SampleTime())));
}

TEST(ScenarioParse, MinimalScenarioTakesTheDocumentedDefaults) {
  const Scenario s = Parse(Minimal());
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.source, "test.json");
  EXPECT_EQ(s.sim.sample_time_s, 1.0);
  EXPECT_EQ(s.sim.substeps, 10);
  EXPECT_EQ(s.sim.seed, 1u);
  EXPECT_EQ(s.plant_file, kDefaultPlantFile);
  EXPECT_EQ(s.plant.k1_cm3_per_pct_s, LoadPlantParameters(kDefaultPlantFile).k1_cm3_per_pct_s);
  for (const SensorOptions& o : s.sim.sensors) {
    EXPECT_EQ(o.noise_std_cm, 0);
    EXPECT_FALSE(o.quantize);
    EXPECT_EQ(o.span_cm, s.plant.tank_height_cm);
  }
  EXPECT_EQ(s.sim.cv1.lag_time_constant_s, 0);
  EXPECT_TRUE(s.initial.steady_state);
  EXPECT_EQ(s.control.mode, ControlMode::kClosedLoop);
  EXPECT_EQ(s.control.u2_held_pct, 10.0);
  EXPECT_EQ(s.control.u1_gains.source, GainSource::kDesigned);
  EXPECT_EQ(s.control.u2_gains.source, GainSource::kDesigned);
  EXPECT_TRUE(s.control.u1_design.discrete);
  EXPECT_TRUE(s.events.empty());
  EXPECT_FALSE(s.stop_on_overflow);
  std::string why;
  EXPECT_TRUE(s.IsValid(&why)) << why;
}

TEST(ScenarioParse, ReadsEveryField) {
  const Scenario s = Parse(R"({
    "schema": "anfis.scenario/1", "name": "full", "description": "d",
    "duration_s": 500, "sample_time_s": 0.5, "substeps": 4, "seed": 77,
    "plant": {"tank_area_cm2": [600, 610, 620], "tank_height_cm": 55, "a12_cm2": 1.2,
              "a23_cm2": 1.2, "a3_cm2": 1.2, "beta12": 0.9, "beta23": 0.8, "beta3": 0.3,
              "k1_cm3_per_pct_s": 1.4, "k2_cm3_per_pct_s": 1.3, "gravity_cm_s2": 981},
    "sensors": [{"noise_std_cm": 0.1}, {"bias_cm": 0.2}, {"quantize": true, "adc_bits": 10}],
    "valves": {"cv1_lag_s": 3, "cv2_lag_s": 1.5},
    "initial": {"levels_cm": [10, 8, 6], "u1_pct": 30},
    "control": {"set_points": [{"t_s": 0, "h3_cm": 15}, {"t_s": 200, "h3_cm": 18}],
                "u2_held_pct": 12, "gains": {"k": [1, 2, 3], "k_i": 0.1}, "u2_gains": "paper",
                "poles_per_s": [-0.05, -0.06, [-0.02, 0.01], [-0.02, -0.01]],
                "discrete_design": false, "tracking_time_s": 20},
    "events": [{"t_s": 300, "type": "reconfigure"},
               {"t_s": 100, "type": "cv1_fault", "fault": "stuck_at_last_position"},
               {"t_s": 100, "type": "sensor_fault", "sensor": 3, "fault": "bias", "bias_cm": -1},
               {"t_s": 50, "type": "drain", "tank": 2, "open": true},
               {"t_s": 60, "type": "inflow", "tank": 1, "q_cm3_s": 12.5},
               {"t_s": 70, "type": "interlock", "isolate_cv1": false}],
    "iae_from_s": 250, "stop_on_overflow": true})");
  EXPECT_EQ(s.description, "d");
  EXPECT_EQ(s.sim.sample_time_s, 0.5);
  EXPECT_EQ(s.sim.substeps, 4);
  EXPECT_EQ(s.sim.seed, 77u);
  EXPECT_TRUE(s.plant_file.empty());
  EXPECT_EQ(s.plant.tank_area_cm2[2], 620);
  EXPECT_EQ(s.sim.sensors[0].noise_std_cm, 0.1);
  EXPECT_EQ(s.sim.sensors[1].bias_cm, 0.2);
  EXPECT_EQ(s.sim.sensors[2].adc_bits, 10);
  EXPECT_EQ(s.sim.sensors[2].span_cm, 55);  // defaults to the tank height
  EXPECT_EQ(s.sim.cv1.lag_time_constant_s, 3);
  EXPECT_EQ(s.sim.cv2.lag_time_constant_s, 1.5);
  EXPECT_FALSE(s.initial.steady_state);
  EXPECT_EQ(s.initial.levels_cm[1], 8);
  EXPECT_EQ(s.initial.u1_pct, 30);
  EXPECT_EQ(s.control.set_points.size(), 2u);
  EXPECT_EQ(s.control.u1_gains.source, GainSource::kExplicit);
  EXPECT_EQ(s.control.u1_gains.gains.k[2], 3);
  EXPECT_EQ(s.control.u1_gains.gains.k_i, 0.1);
  EXPECT_EQ(s.control.u2_gains.source, GainSource::kPaper);
  ASSERT_EQ(s.control.u1_design.poles_per_s.size(), 4u);
  EXPECT_EQ(s.control.u1_design.poles_per_s[2], std::complex<double>(-0.02, 0.01));
  EXPECT_FALSE(s.control.u1_design.discrete);
  EXPECT_EQ(s.control.tracking_time_s, 20);
  // Events sorted by time, ties in file order.
  ASSERT_EQ(s.events.size(), 6u);
  EXPECT_EQ(s.events[0].type, EventType::kDrain);
  EXPECT_EQ(s.events[0].index, 1);
  EXPECT_EQ(s.events[1].type, EventType::kInflow);
  EXPECT_EQ(s.events[1].q_cm3_s, 12.5);
  EXPECT_EQ(s.events[2].type, EventType::kInterlock);
  EXPECT_FALSE(s.events[2].on);
  EXPECT_EQ(s.events[3].type, EventType::kValveFault);
  EXPECT_EQ(s.events[3].valve_fault, ValveFault::kStuckAtLastPosition);
  EXPECT_EQ(s.events[4].type, EventType::kSensorFault);
  EXPECT_EQ(s.events[4].index, 2);
  EXPECT_EQ(s.events[4].bias_cm, -1);
  EXPECT_EQ(s.events[5].type, EventType::kReconfigure);
  EXPECT_EQ(s.iae_from_s, 250);
  EXPECT_TRUE(s.stop_on_overflow);
}

TEST(ScenarioParse, ReadsADriftFault) {
  const Scenario s = Parse(
      Minimal(R"("events": [{"t_s": 30, "type": "sensor_fault", "sensor": 2, "fault": "drift", )"
              R"("rate_cm_s": -0.0125}])"));
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].type, EventType::kSensorFault);
  EXPECT_EQ(s.events[0].sensor_fault, SensorFault::kDrift);
  EXPECT_EQ(s.events[0].index, 1);
  EXPECT_EQ(s.events[0].rate_cm_s, -0.0125);
  EXPECT_EQ(s.events[0].bias_cm, 0);
}

TEST(ScenarioParse, PaperGainsApplyToBothLoopsUnlessU2IsGiven) {
  Scenario s = Parse(R"({"schema": "anfis.scenario/1", "name": "t", "duration_s": 10,
    "control": {"set_points": [{"t_s": 0, "h3_cm": 20}], "gains": "paper"}})");
  EXPECT_EQ(s.control.u2_gains.source, GainSource::kPaper);
  s = Parse(R"({"schema": "anfis.scenario/1", "name": "t", "duration_s": 10,
    "control": {"set_points": [{"t_s": 0, "h3_cm": 20}], "gains": "paper",
                "u2_gains": "designed"}})");
  EXPECT_EQ(s.control.u2_gains.source, GainSource::kDesigned);
}

// Each bad input and the JSON path its error must name.
TEST(ScenarioParse, BadInputNamesTheJsonPath) {
  const std::string sp = R"("control": {"set_points": [{"t_s": 0, "h3_cm": 20}]})";
  // A root object with `members` after the required schema, name and duration.
  auto root = [](const std::string& members) {
    return R"({"schema": "anfis.scenario/1", "name": "t", "duration_s": 100, )" + members + "}";
  };
  // A closed-loop control object with `members` after the set points.
  auto control = [&](const std::string& members) {
    return root(R"("control": {"set_points": [{"t_s": 0, "h3_cm": 20}], )" + members + "}");
  };
  const std::string open_loop =
      R"("control": {"mode": "open_loop", "open_loop": [{"t_s": 0, "u1_pct": 1, "u2_pct": 1}]})";
  // Root members plus one event.
  auto event = [&](const std::string& e) { return root(sp + R"(, "events": [)" + e + "]"); };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {Minimal(R"("colour": 1)"), "test.json: /colour"},
      {R"({"schema": "anfis.scenario/2", "name": "t", "duration_s": 1, )" + sp + "}",
       "test.json: /schema"},
      {R"({"name": "t", "duration_s": 1, )" + sp + "}", "test.json: /schema"},
      {R"({"schema": "anfis.scenario/1", "name": "t", "duration_s": -5, )" + sp + "}",
       "test.json: /duration_s"},
      {R"({"schema": "anfis.scenario/1", "name": "", "duration_s": 5, )" + sp + "}",
       "test.json: /name"},
      {root(R"("substeps": 0, )" + sp), "test.json: /substeps"},
      {root(R"("sample_time_s": 3, )" + sp), "test.json: /duration_s"},
      {root(R"("sample_time_s": "1", )" + sp), "test.json: /sample_time_s"},
      {root(R"("seed": -1, )" + sp), "test.json: /seed"},
      {root(R"("seed": 1.5, )" + sp), "test.json: /seed"},
      {root(R"("plant": "models/plant/missing.json", )" + sp), "models/plant/missing.json"},
      {root(R"("plant": {"beta12": 2}, )" + sp), "test.json: /plant/tank_area_cm2"},
      {root(R"("sensors": {"noise_std_cm": -0.1}, )" + sp), "test.json: /sensors/noise_std_cm"},
      {root(R"("sensors": {"adc_bits": 0}, )" + sp), "test.json: /sensors/adc_bits"},
      {root(R"("sensors": [{}, {}], )" + sp), "test.json: /sensors"},
      {root(R"("sensors": [{}, {"gain": 1}, {}], )" + sp), "test.json: /sensors/1/gain"},
      {root(R"("valves": {"cv3_lag_s": 1}, )" + sp), "test.json: /valves/cv3_lag_s"},
      {root(R"("initial": {"levels_cm": [1, 2], "u1_pct": 3}, )" + sp),
       "test.json: /initial/levels_cm"},
      {root(R"("initial": {"levels_cm": [1, 2, 70], "u1_pct": 3}, )" + sp),
       "test.json: /initial/levels_cm/2"},
      {root(R"("initial": {"levels_cm": [1, 2, 3]}, )" + sp), "test.json: /initial/u1_pct"},
      {root(R"("initial": {"steady_state": true, "u1_pct": 3}, )" + sp),
       "test.json: /initial/u1_pct"},
      {root(R"("name2": 1, )" + sp), "test.json: /name2"},
      {root(R"("events": [])"), "test.json: /control"},
      {root(R"("control": {})"), "test.json: /control/set_points"},
      {root(R"("control": {"set_points": []})"), "test.json: /control/set_points"},
      {root(R"("control": {"set_points": [{"t_s": 5, "h3_cm": 20}]})"),
       "test.json: /control/set_points/0/t_s"},
      {root(R"("control": {"set_points": [{"t_s": 0, "h3_cm": 20}, {"t_s": 0, "h3_cm": 21}]})"),
       "test.json: /control/set_points/1/t_s"},
      {root(R"("control": {"set_points": [{"t_s": 0, "h3_cm": 65}]})"),
       "test.json: /control/set_points/0/h3_cm"},
      {root(R"("control": {"set_points": [{"t_s": 0, "h3": 20}]})"),
       "test.json: /control/set_points/0/h3"},
      {control(R"("mode": "manual")"), "test.json: /control/mode"},
      {control(R"("u2_held_pct": 120)"), "test.json: /control/u2_held_pct"},
      {control(R"("gains": "optimal")"), "test.json: /control/gains"},
      {control(R"("gains": {"k": [1, 2, 3]})"), "test.json: /control/gains/k_i"},
      {control(R"("gains": {"k": [1, 2], "k_i": 1})"), "test.json: /control/gains/k"},
      {control(R"("u2_gains": 3)"), "test.json: /control/u2_gains"},
      {control(R"("poles_per_s": [-1, -2])"), "test.json: /control/poles_per_s"},
      {control(R"("poles_per_s": [-1, -2, -3, 0.5])"), "test.json: /control/poles_per_s"},
      {control(R"("u2_poles_per_s": [-1, -2, [-3, 1], [-3, 2]])"),
       "test.json: /control/u2_poles_per_s"},
      {control(R"("poles_per_s": [-1, -2, -3, [-4]])"), "test.json: /control/poles_per_s/3"},
      {control(R"("tracking_time_s": -1)"), "test.json: /control/tracking_time_s"},
      {control(R"("open_loop": [{"t_s": 0, "u1_pct": 1, "u2_pct": 1}])"),
       "test.json: /control/open_loop"},
      {root(R"("control": {"mode": "open_loop"})"), "test.json: /control/open_loop"},
      {root(R"("control": {"mode": "open_loop", "open_loop": [{"t_s": 0, "u1_pct": 101, )"
            R"("u2_pct": 1}]})"),
       "test.json: /control/open_loop/0/u1_pct"},
      {root(open_loop + R"(, "events": [{"t_s": 1, "type": "reconfigure"}])"),
       "test.json: /events/0/type"},
      {event(R"({"t_s": 1, "type": "explode"})"), "test.json: /events/0/type"},
      {event(R"({"type": "reconfigure"})"), "test.json: /events/0/t_s"},
      {event(R"({"t_s": 1, "type": "reconfigure"}, {"t_s": 101, "type": "reconfigure"})"),
       "test.json: /events/1/t_s"},
      {event(R"({"t_s": 1, "type": "cv1_fault", "fault": "stuck"})"), "test.json: /events/0/fault"},
      {event(R"({"t_s": 1, "type": "cv1_fault", "fault": "none", "tank": 1})"),
       "test.json: /events/0/tank"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 4, "fault": "stuck"})"),
       "test.json: /events/0/sensor"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "bias"})"),
       "test.json: /events/0/bias_cm"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "stuck", "bias_cm": 1})"),
       "test.json: /events/0/bias_cm"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "drift"})"),
       "test.json: /events/0/rate_cm_s"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "drift", )"
             R"("rate_cm_s": "fast"})"),
       "test.json: /events/0/rate_cm_s"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "stuck", )"
             R"("rate_cm_s": 0.01})"),
       "test.json: /events/0/rate_cm_s"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "bias", "bias_cm": 1, )"
             R"("rate_cm_s": 0.01})"),
       "test.json: /events/0/rate_cm_s"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "drift", )"
             R"("rate_cm_s": 0.01, "bias_cm": 1})"),
       "test.json: /events/0/bias_cm"},
      {event(R"({"t_s": 1, "type": "sensor_fault", "sensor": 1, "fault": "ramp"})"),
       "test.json: /events/0/fault"},
      {event(R"({"t_s": 1, "type": "drain", "tank": 0, "open": true})"),
       "test.json: /events/0/tank"},
      {event(R"({"t_s": 1, "type": "drain", "tank": 1, "open": 1})"), "test.json: /events/0/open"},
      {event(R"({"t_s": 1, "type": "inflow", "tank": 1, "q_cm3_s": -3})"),
       "test.json: /events/0/q_cm3_s"},
      {event(R"({"t_s": 1, "type": "interlock"})"), "test.json: /events/0/isolate_cv1"},
      {event(R"(7)"), "test.json: /events/0"},
      {root(sp + R"(, "events": {"t_s": 1})"), "test.json: /events"},
      {root(sp + R"(, "iae_from_s": 500)"), "test.json: /iae_from_s"},
      {root(sp + R"(, "stop_on_overflow": "yes")"), "test.json: /stop_on_overflow"},
  };
  for (const auto& [text, where] : cases) {
    SCOPED_TRACE(text);
    try {
      Parse(text);
      ADD_FAILURE() << "no error, expected one at " << where;
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), where) << e.what();
    }
  }
}

TEST(ScenarioParse, SyntaxErrorNamesLineAndColumn) {
  try {
    Parse("{\n  \"schema\": \"anfis.scenario/1\",\n  \"name\": }");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    // The column is the JSON parser's business; the line must be the one with the error.
    EXPECT_EQ(e.where().rfind("test.json:3:", 0), 0u) << e.where();
  }
}

TEST(ScenarioRun, InvalidScenarioBuiltInCodeIsAnError) {
  Scenario s;
  s.duration_s = -1;
  EXPECT_THROW(RunScenario(s), Error);
  s = Scenario{};
  s.control.set_points = {{0, 20}, {0, 25}};
  std::string why;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("increase"), std::string::npos);
  s = Scenario{};
  ScenarioEvent e;
  e.type = EventType::kSensorFault;
  e.index = 3;
  s.events = {e};
  EXPECT_THROW(RunScenario(s), Error);
  e.index = 0;
  e.sensor_fault = SensorFault::kDrift;
  e.rate_cm_s = std::nan("");
  s.events = {e};
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("rate_cm_s"), std::string::npos) << why;
}

TEST(ScenarioRun, SetPointThatNeedsMoreThanFullValveIsAnError) {
  // h3 = 59 cm with u2 held at 100 % would need a negative u1: no operating point.
  Scenario s;
  s.control.set_points = {{0, 59}};
  s.control.u2_held_pct = 100;
  EXPECT_THROW(RunScenario(s), Error);
}

std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator("models/scenarios")) {
    if (entry.path().extension() == ".json") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(ScenarioFiles, EveryShippedScenarioRunsToAValidRigLog) {
  const std::vector<std::string> paths = ShippedScenarios();
  ASSERT_GE(paths.size(), 7u);
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    const Scenario s = LoadScenario(path);
    EXPECT_EQ(path, "models/scenarios/" + s.name + ".json");  // file named after the scenario
    ScenarioSummary sum;
    const Log log = RunScenario(s, &sum);
    EXPECT_EQ(log.columns, ScenarioTraceColumns());
    EXPECT_EQ(log.rows(),
              static_cast<size_t>(std::llround(s.duration_s / s.sim.sample_time_s)) + 1);
    EXPECT_EQ(sum.samples, log.rows());
    // Written and read back by the strict reader with the rig log's required columns.
    const Log back = ParseLogCsv(FormatLogCsv(log), path);
    EXPECT_EQ(back.values, log.values);
    EXPECT_LT(std::fabs(sum.volume_balance_error_cm3), 1e-9 * sum.ledger.inflow_cm3);
    EXPECT_FALSE(sum.BriefReport().empty());
  }
}

TEST(ScenarioFiles, PaperResultsScenarioIsThePapersAndEndsBackAtTwentyCentimetres) {
  const Scenario s = LoadScenario("models/scenarios/paper-results.json");
  EXPECT_EQ(s.control.set_points.size(), 1u);
  EXPECT_EQ(s.control.set_points[0].h3_cm, 20.0);
  EXPECT_EQ(s.control.u2_held_pct, 10.0);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].type, EventType::kValveFault);
  EXPECT_EQ(s.events[0].valve_fault, ValveFault::kStuckAtMaximum);
  EXPECT_EQ(s.events[0].t_s, 150.0);
  EXPECT_EQ(s.events[1].type, EventType::kReconfigure);
  EXPECT_EQ(s.events[1].t_s, 160.0);
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  EXPECT_FALSE(sum.overflowed);
  EXPECT_EQ(sum.reconfigured_at_s, 160.0);
  EXPECT_NEAR(sum.final_levels_cm[2], 20.0, 0.05);  // noisy sensors: within a few noise sigmas
  const std::string report = sum.BriefReport();
  EXPECT_NE(report.find("stuck_at_maximum at 150"), std::string::npos) << report;
  EXPECT_NE(report.find("reconfiguration   at 160"), std::string::npos) << report;
}

TEST(ScenarioTrace, RowsHoldMeasurementsAndTheCommandsSentAtThatTime) {
  Scenario s;
  s.duration_s = 50;
  s.sim.sensors[0].noise_std_cm = 0.1;
  s.sim.sensors[1].bias_cm = 0.3;
  ScenarioEvent f;
  f.t_s = 20.5;  // between samples: acts from t = 21 s
  f.type = EventType::kValveFault;
  f.valve_fault = ValveFault::kStuckAtMaximum;
  s.events = {f};
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  EXPECT_EQ(At(log, "cv1_fault", 20), 0);
  EXPECT_EQ(At(log, "cv1_fault", 21), ValveFaultCode(ValveFault::kStuckAtMaximum));
  EXPECT_EQ(sum.cv1_fault_at_s, 21.0);
  EXPECT_EQ(At(log, "cv1_pos_pct", 21), 100.0);
  for (double t : {0.0, 10.0, 30.0}) {
    EXPECT_EQ(At(log, "h2_cm", t), At(log, "h2_true_cm", t) + 0.3);
    EXPECT_EQ(At(log, "h3_cm", t), At(log, "h3_true_cm", t));
    EXPECT_EQ(At(log, "u1_pct", t), At(log, "u1_cmd_pct", t));
    EXPECT_EQ(At(log, "u2_pct", t), At(log, "u2_cmd_pct", t));
    EXPECT_EQ(At(log, "r_h3_cm", t), 20.0);
  }
  EXPECT_NE(At(log, "h1_cm", 10), At(log, "h1_true_cm", 10));
  // The command sent at t acts over [t, t + Ts): with no lag the position at t + Ts is it.
  EXPECT_EQ(At(log, "cv2_pos_pct", 11), At(log, "u2_cmd_pct", 10));
  EXPECT_EQ(At(log, "cv1_pos_pct", 11), At(log, "u1_cmd_pct", 10));
}

TEST(ScenarioTrace, SensorDriftGrowsFromTheSampleTheEventActsAt) {
  Scenario s;
  s.duration_s = 600;
  ScenarioEvent drift;
  drift.t_s = 20.5;  // acts from t = 21 s; the readings show it from 22 s on
  drift.type = EventType::kSensorFault;
  drift.sensor_fault = SensorFault::kDrift;
  drift.index = 2;
  drift.rate_cm_s = 0.01;
  s.events = {drift};
  const Log log = RunScenario(s);
  for (double t = 0; t <= 21; t += 1) EXPECT_EQ(At(log, "h3_cm", t), At(log, "h3_true_cm", t));
  for (double t = 21; t <= 600; t += 1) {
    // Noise-free: the measured h3 is the true level plus rate * (t - 21 s), exactly.
    EXPECT_EQ(At(log, "h3_cm", t), At(log, "h3_true_cm", t) + 0.01 * (t - 21)) << "t = " << t;
    EXPECT_EQ(At(log, "h1_cm", t), At(log, "h1_true_cm", t));
  }
  // The loop acts on the drifting reading: the true h3 falls below the set point.
  EXPECT_LT(At(log, "h3_true_cm", 600), 20.0 - 1.0) << At(log, "h3_true_cm", 600);
}

TEST(ScenarioTrace, IaeIsTheSampledIntegralOfTheH3Error) {
  Scenario s;
  s.duration_s = 400;
  s.initial.steady_state = false;
  s.initial.levels_cm = {10, 8, 6};
  s.initial.u1_pct = 50;
  s.iae_from_s = 100;
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  EXPECT_EQ(At(log, "h1_true_cm", 0), 10);
  EXPECT_EQ(sum.initial_op.u1_pct, 50);
  double iae = 0;
  const auto& t = log.Column("t_s");
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i] >= 100) iae += std::fabs(log.Column("r_h3_cm")[i] - log.Column("h3_true_cm")[i]);
  }
  EXPECT_GT(iae, 1.0);
  EXPECT_NEAR(sum.iae_h3_cm_s, iae, 1e-9 * iae);
}

TEST(ScenarioTrace, OpenLoopFollowsTheScheduleAndSettlesOnTheSteadyState) {
  Scenario s;
  s.duration_s = 20000;
  s.control.mode = ControlMode::kOpenLoop;
  s.control.open_loop = {{0, 40, 10}, {500, 60, 20}};
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  const OperatingPoint start = SolveSteadyState(s.plant, 40, 10);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(sum.initial_op.h[i], start.h[i]);
  EXPECT_EQ(At(log, "u1_cmd_pct", 499), 40);
  EXPECT_EQ(At(log, "u1_cmd_pct", 500), 60);
  EXPECT_EQ(At(log, "u2_cmd_pct", 500), 20);
  EXPECT_EQ(At(log, "control_mode", 0), 2);
  const OperatingPoint end = SolveSteadyState(s.plant, 60, 20);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sum.final_levels_cm[i], end.h[i], 1e-3);
}

TEST(ScenarioTrace, StopOnOverflowEndsAtTheFirstSpill) {
  Scenario s;
  s.duration_s = 5000;
  s.control.mode = ControlMode::kOpenLoop;
  s.control.open_loop = {{0, 100, 100}};
  s.initial.steady_state = false;  // no steady state exists inside the tanks at 100 % / 100 %
  s.initial.levels_cm = {50, 45, 40};
  s.initial.u1_pct = 100;
  s.stop_on_overflow = true;
  ScenarioSummary sum;
  const Log log = RunScenario(s, &sum);
  EXPECT_EQ(sum.termination, ScenarioTermination::kStoppedOnOverflow);
  EXPECT_TRUE(sum.overflowed);
  EXPECT_EQ(sum.end_time_s, sum.first_overflow_s);
  EXPECT_EQ(log.rows(), sum.samples);
  EXPECT_LT(log.rows(), 5001u);
  EXPECT_GT(log.Column("spill_cm3").back(), 0);
  EXPECT_EQ(log.Column("spill_cm3")[log.rows() - 2], 0);
  EXPECT_NE(sum.message.find("overflowed"), std::string::npos);
}

}  // namespace
}  // namespace anfis::plant
