// The writer of anfis.scenario/1 (scenario.h): the inverse of ParseScenario in scenario.cc. Keys
// are written in the order the reader's tables in docs/scenario-format.md list them.
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/scenario.h"

namespace anfis::plant {

namespace {

using Json = nlohmann::ordered_json;

// The reader's limits beyond Scenario::IsValid (scenario.cc, ParseScenario).
constexpr int kMaxSubsteps = 10000;
constexpr std::uint64_t kMaxSeed = 9007199254740991ULL;  // 2^53 - 1

Json SensorToJson(const SensorOptions& s) {
  Json j;
  j["noise_std_cm"] = s.noise_std_cm;
  j["bias_cm"] = s.bias_cm;
  j["quantize"] = s.quantize;
  j["adc_bits"] = s.adc_bits;
  j["span_cm"] = s.span_cm;
  return j;
}

// Equal as written: unlike ==, the text tells 0.0 from -0.0, so one object never stands for
// sensors whose values differ in any bit.
bool SameSensor(const SensorOptions& a, const SensorOptions& b) {
  return SensorToJson(a).dump() == SensorToJson(b).dump();
}

Json GainsToJson(const GainSpec& g) {
  switch (g.source) {
    case GainSource::kDesigned:
      return "designed";
    case GainSource::kPaper:
      return "paper";
    case GainSource::kExplicit:
      break;
  }
  Json j;
  j["k"] = Json::array({g.gains.k[0], g.gains.k[1], g.gains.k[2]});
  j["k_i"] = g.gains.k_i;
  return j;
}

// A real pole as a number, a complex one as [re, im] (the reader takes both).
Json PolesToJson(const std::vector<std::complex<double>>& poles) {
  Json j = Json::array();
  for (const std::complex<double>& p : poles) {
    if (p.imag() == 0) {
      j.push_back(p.real());
    } else {
      j.push_back(Json::array({p.real(), p.imag()}));
    }
  }
  return j;
}

Json ControlToJson(const ControlSpec& c) {
  Json j;
  j["mode"] = c.mode == ControlMode::kOpenLoop ? "open_loop" : "closed_loop";
  Json set_points = Json::array();
  for (const SetPoint& sp : c.set_points) {
    set_points.push_back(Json{{"t_s", sp.t_s}, {"h3_cm", sp.h3_cm}});
  }
  j["set_points"] = set_points;
  j["u2_held_pct"] = c.u2_held_pct;
  // Both loops always: the reader infers u2_gains from gains when it is missing.
  j["gains"] = GainsToJson(c.u1_gains);
  j["u2_gains"] = GainsToJson(c.u2_gains);
  if (!c.u1_design.poles_per_s.empty()) j["poles_per_s"] = PolesToJson(c.u1_design.poles_per_s);
  if (!c.u2_design.poles_per_s.empty()) {
    j["u2_poles_per_s"] = PolesToJson(c.u2_design.poles_per_s);
  }
  j["discrete_design"] = c.u1_design.discrete;
  j["tracking_time_s"] = c.tracking_time_s;
  if (c.mode == ControlMode::kOpenLoop) {  // the reader refuses a schedule in closed loop
    Json open_loop = Json::array();
    for (const OpenLoopInput& in : c.open_loop) {
      open_loop.push_back(Json{{"t_s", in.t_s}, {"u1_pct", in.u1_pct}, {"u2_pct", in.u2_pct}});
    }
    j["open_loop"] = open_loop;
  }
  return j;
}

Json EventToJson(const ScenarioEvent& e) {
  Json j;
  j["t_s"] = e.t_s;
  j["type"] = EventTypeName(e.type);
  switch (e.type) {
    case EventType::kValveFault:
      j["fault"] = ValveFaultName(e.valve_fault);
      break;
    case EventType::kSensorFault:
      j["sensor"] = e.index + 1;
      j["fault"] = SensorFaultName(e.sensor_fault);
      if (e.sensor_fault == SensorFault::kBias) j["bias_cm"] = e.bias_cm;
      if (e.sensor_fault == SensorFault::kDrift) j["rate_cm_s"] = e.rate_cm_s;
      break;
    case EventType::kDrain:
      j["tank"] = e.index + 1;
      j["open"] = e.on;
      break;
    case EventType::kInflow:
      j["tank"] = e.index + 1;
      j["q_cm3_s"] = e.q_cm3_s;
      break;
    case EventType::kInterlock:
      j["isolate_cv1"] = e.on;
      break;
    case EventType::kReconfigure:
      break;
  }
  return j;
}

// Why the file format cannot hold `s` (which is valid), or "" when it can.
std::string Unwritable(const Scenario& s) {
  const ControlDesignOptions defaults;
  for (const ControlDesignOptions* d : {&s.control.u1_design, &s.control.u2_design}) {
    const std::string loop = d == &s.control.u1_design ? "u1" : "u2";
    if (d->dominant_poles_per_s != defaults.dominant_poles_per_s) {
      return loop + " design: dominant_poles_per_s other than the default cannot be written";
    }
    if (d->min_head_cm != defaults.min_head_cm) {
      return loop + " design: min_head_cm other than the default (" +
             FormatShortest(defaults.min_head_cm) + " cm) cannot be written";
    }
  }
  if (s.control.u1_design.discrete != s.control.u2_design.discrete) {
    return "the u1 and u2 designs must both be discrete or both continuous (one "
           "discrete_design)";
  }
  if (s.sim.substeps > kMaxSubsteps) {
    return "substeps must be <= " + std::to_string(kMaxSubsteps);
  }
  if (s.sim.seed > kMaxSeed) return "seed must be <= 2^53 - 1 (" + std::to_string(kMaxSeed) + ")";
  if (s.iae_from_s > s.duration_s) return "iae_from_s must be <= duration_s";
  return "";
}

}  // namespace

Json ScenarioToJson(const Scenario& s) {
  std::string why;
  if (!s.IsValid(&why)) throw Error("scenario " + s.name, why);
  why = Unwritable(s);
  if (!why.empty()) throw Error("scenario " + s.name, why);

  Json j;
  j["schema"] = "anfis.scenario/1";
  j["name"] = s.name;
  j["description"] = s.description;
  j["duration_s"] = s.duration_s;
  j["sample_time_s"] = s.sim.sample_time_s;
  j["substeps"] = s.sim.substeps;
  j["plant"] = PlantParametersToJson(s.plant);
  j["seed"] = s.sim.seed;
  const auto& sensors = s.sim.sensors;
  if (SameSensor(sensors[0], sensors[1]) && SameSensor(sensors[0], sensors[2])) {
    j["sensors"] = SensorToJson(sensors[0]);
  } else {
    j["sensors"] =
        Json::array({SensorToJson(sensors[0]), SensorToJson(sensors[1]), SensorToJson(sensors[2])});
  }
  j["valves"] = Json{{"cv1_lag_s", s.sim.cv1.lag_time_constant_s},
                     {"cv2_lag_s", s.sim.cv2.lag_time_constant_s}};
  Json initial;
  initial["steady_state"] = s.initial.steady_state;
  if (!s.initial.steady_state) {
    initial["levels_cm"] =
        Json::array({s.initial.levels_cm[0], s.initial.levels_cm[1], s.initial.levels_cm[2]});
    initial["u1_pct"] = s.initial.u1_pct;
  }
  j["initial"] = initial;
  j["control"] = ControlToJson(s.control);
  Json events = Json::array();
  for (const ScenarioEvent& e : s.events) events.push_back(EventToJson(e));
  j["events"] = events;
  j["iae_from_s"] = s.iae_from_s;
  j["stop_on_overflow"] = s.stop_on_overflow;
  return j;
}

void WriteScenarioFile(const std::string& path, const Scenario& scenario) {
  std::string text;
  try {
    text = DumpJson(ScenarioToJson(scenario));
  } catch (const Error& e) {
    throw Error(path, e.where() + ": " + e.what_only());
  } catch (const nlohmann::json::exception& e) {  // a name or description that is not UTF-8
    throw Error(path, "scenario " + scenario.name + ": " + e.what());
  }
  WriteFileAtomically(path, text);
}

}  // namespace anfis::plant
