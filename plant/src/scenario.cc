#include "anfis/plant/scenario.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"

namespace anfis::plant {

namespace {

constexpr const char* kSchema = "anfis.scenario/1";

// The trace ends exactly at duration_s only when it is a whole number of samples.
bool WholeSamples(double duration_s, double sample_time_s) {
  const double n = std::round(duration_s / sample_time_s);
  return n >= 1 && std::fabs(n * sample_time_s - duration_s) <= 1e-9 * duration_s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Names.

const char* EventTypeName(EventType t) {
  switch (t) {
    case EventType::kValveFault:
      return "cv1_fault";
    case EventType::kSensorFault:
      return "sensor_fault";
    case EventType::kDrain:
      return "drain";
    case EventType::kInflow:
      return "inflow";
    case EventType::kInterlock:
      return "interlock";
    case EventType::kReconfigure:
      return "reconfigure";
  }
  return "cv1_fault";
}

const char* ScenarioTerminationName(ScenarioTermination t) {
  return t == ScenarioTermination::kCompleted ? "completed" : "stopped_on_overflow";
}

const std::vector<std::string>& ScenarioTraceColumns() {
  static const std::vector<std::string> columns = {
      "t_s",         "u1_pct",     "u2_pct",       "h1_cm",      "h2_cm",
      "h3_cm",       "r_h3_cm",    "u1_cmd_pct",   "u2_cmd_pct", "cv1_pos_pct",
      "cv2_pos_pct", "u1_loop_ma", "h1_true_cm",   "h2_true_cm", "h3_true_cm",
      "pump1_on",    "cv1_fault",  "control_mode", "spill_cm3"};
  return columns;
}

// ---------------------------------------------------------------------------------------------
// Validation of a scenario built in code (the parser reports the same problems with a JSON
// path).

bool Scenario::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  std::string why;
  if (name.empty()) return fail("name must not be empty");
  if (!(std::isfinite(duration_s) && duration_s > 0)) return fail("duration_s must be > 0");
  if (!sim.IsValid(&why)) return fail(why);
  if (duration_s / sim.sample_time_s > 1e8) return fail("more than 1e8 samples");
  if (!WholeSamples(duration_s, sim.sample_time_s)) {
    return fail("duration_s must be a whole number of samples");
  }
  if (!plant.IsValid(&why)) return fail("plant: " + why);
  if (!initial.steady_state) {
    for (double h : initial.levels_cm) {
      if (!(std::isfinite(h) && h >= 0 && h <= plant.tank_height_cm)) {
        return fail("initial levels must be inside the tanks");
      }
    }
    if (!(std::isfinite(initial.u1_pct) && initial.u1_pct >= 0 && initial.u1_pct <= 100)) {
      return fail("initial u1_pct must be in [0, 100]");
    }
  }
  const ControlSpec& c = control;
  if (c.set_points.empty() || c.set_points[0].t_s != 0) {
    return fail("the first set point must be at t_s = 0");
  }
  for (std::size_t i = 0; i < c.set_points.size(); ++i) {
    const SetPoint& s = c.set_points[i];
    if (!(std::isfinite(s.t_s) && std::isfinite(s.h3_cm))) return fail("set points: not finite");
    if (i > 0 && !(s.t_s > c.set_points[i - 1].t_s)) {
      return fail("set point times must increase");
    }
    if (!(s.h3_cm > 0 && s.h3_cm < plant.tank_height_cm)) {
      return fail("set points must be inside (0, tank height) cm");
    }
  }
  if (!(std::isfinite(c.u2_held_pct) && c.u2_held_pct >= 0 && c.u2_held_pct <= 100)) {
    return fail("u2_held_pct must be in [0, 100]");
  }
  for (const GainSpec* g : {&c.u1_gains, &c.u2_gains}) {
    if (g->source != GainSource::kExplicit) continue;
    for (double k : g->gains.k) {
      if (!std::isfinite(k)) return fail("explicit gains must be finite");
    }
    if (!std::isfinite(g->gains.k_i)) return fail("explicit gains must be finite");
  }
  for (const ControlDesignOptions* d : {&c.u1_design, &c.u2_design}) {
    ControlDesignOptions o = *d;
    o.sample_time_s = sim.sample_time_s;
    if (!o.IsValid(&why)) return fail((d == &c.u1_design ? "u1 design: " : "u2 design: ") + why);
  }
  if (!(std::isfinite(c.tracking_time_s) && c.tracking_time_s >= 0)) {
    return fail("tracking_time_s must be >= 0");
  }
  if (c.mode == ControlMode::kOpenLoop) {
    if (c.open_loop.empty() || c.open_loop[0].t_s != 0) {
      return fail("the first open-loop input must be at t_s = 0");
    }
    for (std::size_t i = 0; i < c.open_loop.size(); ++i) {
      const OpenLoopInput& in = c.open_loop[i];
      if (i > 0 && !(in.t_s > c.open_loop[i - 1].t_s)) {
        return fail("open-loop input times must increase");
      }
      for (double u : {in.u1_pct, in.u2_pct}) {
        if (!(std::isfinite(u) && u >= 0 && u <= 100)) {
          return fail("open-loop inputs must be in [0, 100] %");
        }
      }
    }
  }
  for (std::size_t i = 0; i < events.size(); ++i) {
    const ScenarioEvent& e = events[i];
    const std::string at = "event " + std::to_string(i) + ": ";
    if (!(std::isfinite(e.t_s) && e.t_s >= 0 && e.t_s <= duration_s)) {
      return fail(at + "t_s must be in [0, duration_s]");
    }
    if (i > 0 && e.t_s < events[i - 1].t_s) return fail(at + "events must be in time order");
    if (e.index < 0 || e.index > 2) return fail(at + "tank or sensor index must be 0..2");
    if (!std::isfinite(e.bias_cm)) return fail(at + "bias_cm must be finite");
    if (!std::isfinite(e.rate_cm_s)) return fail(at + "rate_cm_s must be finite");
    if (!(std::isfinite(e.q_cm3_s) && e.q_cm3_s >= 0)) return fail(at + "q_cm3_s must be >= 0");
    if (e.type == EventType::kReconfigure && c.mode != ControlMode::kClosedLoop) {
      return fail(at + "reconfigure needs control mode closed_loop");
    }
  }
  if (!(std::isfinite(iae_from_s) && iae_from_s >= 0)) return fail("iae_from_s must be >= 0");
  return true;
}

// ---------------------------------------------------------------------------------------------
// Parsing.

namespace {

std::complex<double> ParsePole(const JsonCursor& j) {
  if (j.raw().is_array()) {
    const std::vector<double> v = j.NumberArray(2);
    return {v[0], v[1]};
  }
  return {j.Number(), 0.0};
}

// Poles given in a scenario, validated as the design will (4 poles, Re < 0, conjugate pairs).
std::vector<std::complex<double>> ParsePoles(const JsonCursor& j, ControlInput input) {
  ControlDesignOptions o;
  o.input = input;
  o.poles_per_s.clear();
  for (std::size_t i = 0; i < j.Size(); ++i) o.poles_per_s.push_back(ParsePole(j[i]));
  std::string why;
  if (!o.IsValid(&why)) j.Fail(why);
  return o.poles_per_s;
}

GainSpec ParseGains(const JsonCursor& j) {
  GainSpec g;
  if (j.raw().is_string()) {
    g.source =
        j.Choice({"designed", "paper"}) == "paper" ? GainSource::kPaper : GainSource::kDesigned;
    return g;
  }
  if (!j.raw().is_object()) {
    j.Fail("expected \"designed\", \"paper\" or an object {\"k\": [K1, K2, K3], \"k_i\": K_I}");
  }
  j.RejectUnknownKeys({"k", "k_i"});
  const std::vector<double> k = j["k"].NumberArray(3);
  g.source = GainSource::kExplicit;
  g.gains.k[0] = k[0];
  g.gains.k[1] = k[1];
  g.gains.k[2] = k[2];
  g.gains.k_i = j["k_i"].Number();
  return g;
}

SensorOptions ParseSensor(const JsonCursor& j, double tank_height_cm) {
  j.RejectUnknownKeys({"noise_std_cm", "bias_cm", "quantize", "adc_bits", "span_cm"});
  SensorOptions s;
  s.span_cm = tank_height_cm;
  if (j.Has("noise_std_cm")) s.noise_std_cm = j["noise_std_cm"].NonNegativeNumber();
  if (j.Has("bias_cm")) s.bias_cm = j["bias_cm"].Number();
  s.quantize = j.BoolOr("quantize", s.quantize);
  if (j.Has("adc_bits")) s.adc_bits = static_cast<int>(j["adc_bits"].IntegerInRange(1, 24));
  if (j.Has("span_cm")) s.span_cm = j["span_cm"].PositiveNumber();
  return s;
}

int ParseTank(const JsonCursor& j) { return static_cast<int>(j.IntegerInRange(1, 3)) - 1; }

ScenarioEvent ParseEvent(const JsonCursor& j, double duration_s) {
  j.RequireObject();
  ScenarioEvent e;
  const std::string type = j["type"].Choice(
      {"cv1_fault", "sensor_fault", "drain", "inflow", "interlock", "reconfigure"});
  e.t_s = j["t_s"].NumberInRange(0.0, duration_s);
  if (type == "cv1_fault") {
    j.RejectUnknownKeys({"t_s", "type", "fault"});
    e.type = EventType::kValveFault;
    e.valve_fault =
        ParseValveFault(j["fault"].Choice({"none", "stuck_at_minimum", "stuck_at_maximum",
                                           "stuck_at_last_position", "controller_failure"}));
  } else if (type == "sensor_fault") {
    j.RejectUnknownKeys({"t_s", "type", "sensor", "fault", "bias_cm", "rate_cm_s"});
    e.type = EventType::kSensorFault;
    e.index = ParseTank(j["sensor"]);
    e.sensor_fault = ParseSensorFault(j["fault"].Choice({"none", "bias", "stuck", "drift"}));
    if (e.sensor_fault == SensorFault::kBias) {
      e.bias_cm = j["bias_cm"].Number();
    } else if (j.Has("bias_cm")) {
      j["bias_cm"].Fail("bias_cm applies only to fault \"bias\"");
    }
    if (e.sensor_fault == SensorFault::kDrift) {
      e.rate_cm_s = j["rate_cm_s"].Number();
    } else if (j.Has("rate_cm_s")) {
      j["rate_cm_s"].Fail("rate_cm_s applies only to fault \"drift\"");
    }
  } else if (type == "drain") {
    j.RejectUnknownKeys({"t_s", "type", "tank", "open"});
    e.type = EventType::kDrain;
    e.index = ParseTank(j["tank"]);
    e.on = j["open"].Bool();
  } else if (type == "inflow") {
    j.RejectUnknownKeys({"t_s", "type", "tank", "q_cm3_s"});
    e.type = EventType::kInflow;
    e.index = ParseTank(j["tank"]);
    e.q_cm3_s = j["q_cm3_s"].NonNegativeNumber();
  } else if (type == "interlock") {
    j.RejectUnknownKeys({"t_s", "type", "isolate_cv1"});
    e.type = EventType::kInterlock;
    e.on = j["isolate_cv1"].Bool();
  } else {
    j.RejectUnknownKeys({"t_s", "type"});
    e.type = EventType::kReconfigure;
  }
  return e;
}

ControlSpec ParseControl(const JsonCursor& j, const PlantParameters& plant) {
  j.RejectUnknownKeys({"mode", "set_points", "u2_held_pct", "gains", "u2_gains", "poles_per_s",
                       "u2_poles_per_s", "discrete_design", "tracking_time_s", "open_loop"});
  ControlSpec c;
  if (j.Has("mode")) {
    c.mode = j["mode"].Choice({"closed_loop", "open_loop"}) == "open_loop"
                 ? ControlMode::kOpenLoop
                 : ControlMode::kClosedLoop;
  }
  if (j.Has("set_points")) {
    const JsonCursor sp = j["set_points"];
    if (sp.Size() == 0) sp.Fail("needs at least one set point");
    c.set_points.clear();
    for (std::size_t i = 0; i < sp.Size(); ++i) {
      const JsonCursor s = sp[i];
      s.RejectUnknownKeys({"t_s", "h3_cm"});
      SetPoint point;
      point.t_s = s["t_s"].NonNegativeNumber();
      if (i == 0 && point.t_s != 0) s["t_s"].Fail("the first set point must be at t_s = 0");
      if (i > 0 && !(point.t_s > c.set_points.back().t_s)) {
        s["t_s"].Fail("set point times must increase");
      }
      point.h3_cm = s["h3_cm"].Number();
      if (!(point.h3_cm > 0 && point.h3_cm < plant.tank_height_cm)) {
        s["h3_cm"].Fail("set point must be inside (0, " +
                        FormatSignificant(plant.tank_height_cm, 6) + ") cm");
      }
      c.set_points.push_back(point);
    }
  } else if (c.mode == ControlMode::kClosedLoop) {
    (void)j["set_points"];  // throws: required in closed loop
  }
  if (j.Has("u2_held_pct")) c.u2_held_pct = j["u2_held_pct"].NumberInRange(0.0, 100.0);
  if (j.Has("gains")) c.u1_gains = ParseGains(j["gains"]);
  if (j.Has("u2_gains")) {
    c.u2_gains = ParseGains(j["u2_gains"]);
  } else if (c.u1_gains.source == GainSource::kPaper) {
    c.u2_gains.source = GainSource::kPaper;  // the paper uses the same values for u2
  }
  c.u2_design.input = ControlInput::kU2;
  if (j.Has("poles_per_s")) {
    c.u1_design.poles_per_s = ParsePoles(j["poles_per_s"], ControlInput::kU1);
  }
  if (j.Has("u2_poles_per_s")) {
    c.u2_design.poles_per_s = ParsePoles(j["u2_poles_per_s"], ControlInput::kU2);
  }
  c.u1_design.discrete = c.u2_design.discrete = j.BoolOr("discrete_design", true);
  if (j.Has("tracking_time_s")) c.tracking_time_s = j["tracking_time_s"].NonNegativeNumber();
  if (j.Has("open_loop")) {
    if (c.mode != ControlMode::kOpenLoop) {
      j["open_loop"].Fail("an open-loop schedule needs \"mode\": \"open_loop\"");
    }
    const JsonCursor ol = j["open_loop"];
    if (ol.Size() == 0) ol.Fail("needs at least one input");
    for (std::size_t i = 0; i < ol.Size(); ++i) {
      const JsonCursor s = ol[i];
      s.RejectUnknownKeys({"t_s", "u1_pct", "u2_pct"});
      OpenLoopInput in;
      in.t_s = s["t_s"].NonNegativeNumber();
      if (i == 0 && in.t_s != 0) s["t_s"].Fail("the first input must be at t_s = 0");
      if (i > 0 && !(in.t_s > c.open_loop.back().t_s)) s["t_s"].Fail("times must increase");
      in.u1_pct = s["u1_pct"].NumberInRange(0.0, 100.0);
      in.u2_pct = s["u2_pct"].NumberInRange(0.0, 100.0);
      c.open_loop.push_back(in);
    }
  } else if (c.mode == ControlMode::kOpenLoop) {
    (void)j["open_loop"];  // throws: required in open loop
  }
  return c;
}

}  // namespace

Scenario ParseScenario(const JsonCursor& j) {
  j.RejectUnknownKeys({"schema", "name", "description", "duration_s", "sample_time_s", "substeps",
                       "plant", "seed", "sensors", "valves", "initial", "control", "events",
                       "iae_from_s", "stop_on_overflow"});
  if (j["schema"].String() != kSchema) {
    j["schema"].Fail(std::string("unsupported schema (expected \"") + kSchema + "\")");
  }
  Scenario s;
  s.source = j.source();
  s.name = j["name"].String();
  if (s.name.empty()) j["name"].Fail("must not be empty");
  s.description = j.StringOr("description", "");
  s.duration_s = j["duration_s"].PositiveNumber();
  if (j.Has("sample_time_s")) s.sim.sample_time_s = j["sample_time_s"].PositiveNumber();
  if (s.duration_s / s.sim.sample_time_s > 1e8) j["duration_s"].Fail("more than 1e8 samples");
  if (!WholeSamples(s.duration_s, s.sim.sample_time_s)) {
    j["duration_s"].Fail("must be a whole number of samples of " +
                         FormatSignificant(s.sim.sample_time_s, 6) + " s");
  }
  if (j.Has("substeps")) s.sim.substeps = static_cast<int>(j["substeps"].IntegerInRange(1, 10000));

  if (!j.Has("plant")) {
    s.plant = LoadPlantParameters(s.plant_file);
  } else if (j["plant"].raw().is_string()) {
    s.plant_file = j["plant"].String();
    s.plant = LoadPlantParameters(s.plant_file);
  } else {
    s.plant_file.clear();
    s.plant = ParsePlantParameters(j["plant"]);
  }

  if (j.Has("seed")) {
    s.sim.seed = static_cast<std::uint64_t>(j["seed"].IntegerInRange(0, 9007199254740991LL));
  }
  SensorOptions sensor_default;
  sensor_default.span_cm = s.plant.tank_height_cm;
  s.sim.sensors = {sensor_default, sensor_default, sensor_default};
  if (j.Has("sensors")) {
    const JsonCursor sj = j["sensors"];
    if (sj.raw().is_array()) {
      if (sj.Size() != 3) sj.Fail("expected one object per sensor L1-L3 (3)");
      for (std::size_t i = 0; i < 3; ++i) {
        s.sim.sensors[i] = ParseSensor(sj[i], s.plant.tank_height_cm);
      }
    } else {
      const SensorOptions one = ParseSensor(sj, s.plant.tank_height_cm);
      s.sim.sensors = {one, one, one};
    }
  }
  if (j.Has("valves")) {
    const JsonCursor v = j["valves"];
    v.RejectUnknownKeys({"cv1_lag_s", "cv2_lag_s"});
    if (v.Has("cv1_lag_s")) s.sim.cv1.lag_time_constant_s = v["cv1_lag_s"].NonNegativeNumber();
    if (v.Has("cv2_lag_s")) s.sim.cv2.lag_time_constant_s = v["cv2_lag_s"].NonNegativeNumber();
  }

  if (j.Has("control")) {
    s.control = ParseControl(j["control"], s.plant);
  } else {
    (void)j["control"];  // throws: required
  }

  if (j.Has("initial")) {
    const JsonCursor in = j["initial"];
    in.RejectUnknownKeys({"steady_state", "levels_cm", "u1_pct"});
    s.initial.steady_state = in.BoolOr("steady_state", !in.Has("levels_cm"));
    if (s.initial.steady_state) {
      for (const char* key : {"levels_cm", "u1_pct"}) {
        if (in.Has(key)) in[key].Fail("not used with \"steady_state\": true");
      }
    } else {
      in["levels_cm"].NumberArray(3);
      for (std::size_t i = 0; i < 3; ++i) {
        s.initial.levels_cm[i] = in["levels_cm"][i].NumberInRange(0.0, s.plant.tank_height_cm);
      }
      s.initial.u1_pct = in["u1_pct"].NumberInRange(0.0, 100.0);
    }
  }

  if (j.Has("events")) {
    const JsonCursor ev = j["events"];
    for (std::size_t i = 0; i < ev.Size(); ++i) {
      ScenarioEvent e = ParseEvent(ev[i], s.duration_s);
      if (e.type == EventType::kReconfigure && s.control.mode != ControlMode::kClosedLoop) {
        ev[i]["type"].Fail("reconfigure needs control mode \"closed_loop\"");
      }
      s.events.push_back(e);
    }
    std::stable_sort(s.events.begin(), s.events.end(),
                     [](const ScenarioEvent& a, const ScenarioEvent& b) { return a.t_s < b.t_s; });
  }
  if (j.Has("iae_from_s")) s.iae_from_s = j["iae_from_s"].NumberInRange(0.0, s.duration_s);
  s.stop_on_overflow = j.BoolOr("stop_on_overflow", false);

  std::string why;
  if (!s.IsValid(&why)) j.Fail(why);
  return s;
}

Scenario LoadScenario(const std::string& path) {
  return ParseScenario(JsonCursor::ParseFile(path));
}

// ---------------------------------------------------------------------------------------------
// Running.

namespace {

template <typename Entry>
const Entry& ScheduleAt(const std::vector<Entry>& schedule, double t_s) {
  std::size_t k = 0;
  while (k + 1 < schedule.size() && schedule[k + 1].t_s <= t_s) ++k;
  return schedule[k];
}

runtime::StateFeedbackConfig<double> LoopConfig(const runtime::StateFeedbackGains<double>& g,
                                                const Scenario& s) {
  runtime::StateFeedbackConfig<double> c{};
  c.gains = g;
  c.sample_time_s = s.sim.sample_time_s;
  c.u_min_pct = 0;
  c.u_max_pct = 100;
  c.tracking_time_s = s.control.tracking_time_s;
  return c;
}

}  // namespace

bool Reached(double t_s, double event_t_s, double ts) { return event_t_s <= t_s + 1e-9 * ts; }

double SetPointAt(const ControlSpec& control, double t_s) {
  return ScheduleAt(control.set_points, t_s).h3_cm;
}

bool ApplyPlantEvent(const ScenarioEvent& e, Simulator* sim) {
  switch (e.type) {
    case EventType::kValveFault:
      sim->InjectValveFault(e.valve_fault);
      return true;
    case EventType::kSensorFault:
      sim->InjectSensorFault(e.index, e.sensor_fault,
                             e.sensor_fault == SensorFault::kDrift ? e.rate_cm_s : e.bias_cm);
      return true;
    case EventType::kDrain:
      sim->SetDrain(e.index, e.on);
      return true;
    case EventType::kInflow:
      sim->SetExtraInflow(e.index, e.q_cm3_s);
      return true;
    case EventType::kInterlock:
      sim->SetInterlock(e.on);
      return true;
    case EventType::kReconfigure:
      return false;
  }
  return false;
}

Log RunScenario(const Scenario& s, ScenarioSummary* summary_out) {
  std::string why;
  if (!s.IsValid(&why)) throw Error("scenario " + s.name, why);
  const PlantParameters& p = s.plant;
  const ControlSpec& c = s.control;
  const bool closed = c.mode == ControlMode::kClosedLoop;
  const double ts = s.sim.sample_time_s;

  ScenarioSummary sum;
  sum.name = s.name;
  sum.iae_from_s = s.iae_from_s;

  // The steady state of the first set point (closed loop) or first input (open loop): the
  // default starting state and the u1 loop's design point. Solved only when needed, so that an
  // explicit start may lie where no steady state exists (an overflowing open-loop run).
  const double r0 = c.set_points[0].h3_cm;
  auto design_op = [&]() {
    return closed ? SolveOperatingPointForH3(p, r0, c.u2_held_pct)
                  : SolveSteadyState(p, c.open_loop[0].u1_pct, c.open_loop[0].u2_pct);
  };
  OperatingPoint start;
  if (s.initial.steady_state) {
    start = design_op();
  } else {
    start.h = s.initial.levels_cm;
    start.u1_pct = s.initial.u1_pct;
    start.u2_pct = closed ? c.u2_held_pct : c.open_loop[0].u2_pct;
  }
  sum.initial_op = start;

  auto gains_for = [&](const GainSpec& spec, bool u1_loop, double r) {
    switch (spec.source) {
      case GainSource::kPaper:
        return PaperGains();
      case GainSource::kExplicit:
        return spec.gains;
      case GainSource::kDesigned:
        break;
    }
    ControlDesignOptions o = u1_loop ? c.u1_design : c.u2_design;
    o.input = u1_loop ? ControlInput::kU1 : ControlInput::kU2;
    o.sample_time_s = ts;
    const OperatingPoint op = u1_loop ? (s.initial.steady_state ? start : design_op())
                                      : SolveOperatingPointForH3WithU2(p, r, 0.0);
    return DesignStateFeedback(p, op, o);
  };

  Simulator sim(p, s.sim, start.h, start.u1_pct, start.u2_pct);
  Levels y = sim.Measure();

  runtime::StateFeedbackController<double> u1_loop, u2_loop;
  if (closed) {
    sum.u1_gains = gains_for(c.u1_gains, true, r0);
    u1_loop = runtime::StateFeedbackController<double>(LoopConfig(sum.u1_gains, s));
    u1_loop.Reset(start.u1_pct, y.data());
  }
  bool reconfigured = false;
  double u2_cmd = start.u2_pct;  // the command in force, for the bumpless hand-over

  Log log;
  log.columns = ScenarioTraceColumns();
  log.values.assign(log.columns.size(), {});
  const long long n = static_cast<long long>(std::llround(s.duration_s / ts));
  for (auto& column : log.values) column.reserve(static_cast<std::size_t>(n + 1));

  const double v0 = sim.StoredVolume();
  std::size_t next_event = 0;
  for (long long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * ts;
    const double r = ScheduleAt(c.set_points, t).h3_cm;
    while (next_event < s.events.size() && Reached(t, s.events[next_event].t_s, ts)) {
      const ScenarioEvent& e = s.events[next_event++];
      if (e.type == EventType::kValveFault) {
        sum.cv1_fault = e.valve_fault;
        sum.cv1_fault_at_s = t;
      }
      if (ApplyPlantEvent(e, &sim) || reconfigured) continue;
      reconfigured = true;  // kReconfigure
      sim.SetInterlock(true);
      sum.reconfigured_at_s = t;
      sum.u2_gains = gains_for(c.u2_gains, false, r);
      u2_loop = runtime::StateFeedbackController<double>(LoopConfig(sum.u2_gains, s));
      u2_loop.Reset(u2_cmd, y.data());
    }

    double u1 = 0, u2 = 0;
    int mode = 2;
    if (!closed) {
      const OpenLoopInput& in = ScheduleAt(c.open_loop, t);
      u1 = in.u1_pct;
      u2 = in.u2_pct;
    } else if (!reconfigured) {
      u1 = u1_loop.Step(y.data(), r);
      u2 = c.u2_held_pct;
      mode = 0;
    } else {
      u1 = 0;  // u1 stopped; CV1 isolated by the interlock
      u2 = u2_loop.Step(y.data(), r);
      mode = 1;
    }
    u2_cmd = u2;

    const Levels& h = sim.levels();
    const double spill = sim.ledger().spill_cm3;
    const double row[] = {t,
                          sim.U1Seen(u1),
                          u2,
                          y[0],
                          y[1],
                          y[2],
                          r,
                          u1,
                          u2,
                          sim.cv1_position_pct(),
                          sim.cv2_position_pct(),
                          sim.U1LoopCurrentMa(u1),
                          h[0],
                          h[1],
                          h[2],
                          sim.pump1_on() ? 1.0 : 0.0,
                          static_cast<double>(ValveFaultCode(sim.cv1_fault())),
                          static_cast<double>(mode),
                          spill};
    for (std::size_t i = 0; i < log.values.size(); ++i) log.values[i].push_back(row[i]);

    for (int i = 0; i < 3; ++i) sum.peak_levels_cm[i] = std::max(sum.peak_levels_cm[i], h[i]);
    if (k < n && Reached(t, s.iae_from_s, ts)) sum.iae_h3_cm_s += ts * std::fabs(r - h[2]);
    if (spill > 0 && !sum.overflowed) {
      sum.overflowed = true;
      sum.first_overflow_s = t;
    }
    sum.samples = static_cast<std::size_t>(k + 1);
    sum.end_time_s = t;
    if (spill > 0 && s.stop_on_overflow) {
      sum.termination = ScenarioTermination::kStoppedOnOverflow;
      break;
    }
    if (k == n) break;
    y = sim.Step(u1, u2).y;
  }

  // Final state at the last row (the loop never steps past it).
  sum.final_levels_cm = sim.levels();
  sum.ledger = sim.ledger();
  sum.total_spill_cm3 = sum.ledger.spill_cm3;
  sum.spill_per_tank_cm3 = sum.ledger.spill_per_tank_cm3;
  sum.volume_balance_error_cm3 =
      (sim.StoredVolume() - v0) - (sum.ledger.inflow_cm3 - sum.ledger.outflow_cm3 -
                                   sum.ledger.spill_cm3 + sum.ledger.dry_clamp_cm3);
  if (sum.termination == ScenarioTermination::kCompleted) {
    sum.message = "ran " + std::to_string(sum.samples) +
                  " samples to t = " + FormatSignificant(sum.end_time_s, 6) + " s";
  } else {
    int tank = 0;
    for (int i = 1; i < 3; ++i) {
      if (sum.spill_per_tank_cm3[i] > sum.spill_per_tank_cm3[tank]) tank = i;
    }
    sum.message = "stopped at t = " + FormatSignificant(sum.end_time_s, 6) + " s: tank " +
                  std::to_string(tank + 1) + " overflowed";
  }
  if (summary_out) *summary_out = sum;
  return log;
}

std::string ScenarioSummary::BriefReport() const {
  const auto f = [](double v) { return FormatFixedPrintf(v, 2); };
  std::string s =
      "scenario " + name + ": " + ScenarioTerminationName(termination) + " (" + message + ")\n";
  s += "  levels h1/h2/h3   final " + f(final_levels_cm[0]) + " / " + f(final_levels_cm[1]) +
       " / " + f(final_levels_cm[2]) + " cm, peak " + f(peak_levels_cm[0]) + " / " +
       f(peak_levels_cm[1]) + " / " + f(peak_levels_cm[2]) + " cm\n";
  s += "  CV1 fault         ";
  if (cv1_fault_at_s >= 0) {
    s += std::string(ValveFaultName(cv1_fault)) + " at " + f(cv1_fault_at_s) + " s\n";
  } else {
    s += "none\n";
  }
  s += "  reconfiguration   ";
  if (reconfigured_at_s >= 0) {
    s += "at " + f(reconfigured_at_s) + " s (CV1 isolated, u2 state feedback)\n";
  } else {
    s += "none\n";
  }
  s += "  overflow          ";
  if (overflowed) {
    s += "yes, from " + f(first_overflow_s) + " s, spill " + f(total_spill_cm3) + " cm^3 (T1 " +
         f(spill_per_tank_cm3[0]) + ", T2 " + f(spill_per_tank_cm3[1]) + ", T3 " +
         f(spill_per_tank_cm3[2]) + ")\n";
  } else {
    s += "none\n";
  }
  s += "  IAE of h3         " + f(iae_h3_cm_s) + " cm.s from " + f(iae_from_s) + " s\n";
  s += "  volume balance    " + FormatSignificant(volume_balance_error_cm3, 3) + " cm^3 of " +
       FormatSignificant(ledger.inflow_cm3, 3) +
       " cm^3 in";  // no final newline: callers add their own
  return s;
}

}  // namespace anfis::plant
