#include "anfis/validation/campaign_scenario.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/random.h"
#include "anfis/plant/simulator.h"

namespace anfis::validation {

namespace {

double Draw(Random* r, const ParamRange& p) { return p.fixed() ? p.lo : r->Uniform(p.lo, p.hi); }
bool Chance(Random* r, double p) { return p >= 1 || (p > 0 && r->Uniform() < p); }
double Sign(Random* r) { return r->UniformInt(0, 1) == 0 ? 1.0 : -1.0; }
double Clamp(double x, double lo, double hi) { return std::min(hi, std::max(lo, x)); }

// Seeds of written scenarios are exact JSON numbers: at most 2^53 - 1.
constexpr std::uint64_t kSeedMask = (std::uint64_t{1} << 53) - 1;

// Times of events in whole samples, so that a written scenario says exactly what ran.
double OnSample(double t_s, double ts) { return std::round(t_s / ts) * ts; }

DrawnRig DrawRig(Random* r, const RigVariationSpec& v) {
  DrawnRig rig;
  if (v.noise) rig.noise_std_cm = Draw(r, v.noise_std_cm);
  if (v.cv1_lag) rig.cv1_lag_s = Draw(r, v.cv1_lag_s);
  if (v.cv2_lag) rig.cv2_lag_s = Draw(r, v.cv2_lag_s);
  if (v.adc_bits) {
    rig.adc_bits = static_cast<int>(r->UniformInt(static_cast<std::int64_t>(v.adc_bits_range.lo),
                                                  static_cast<std::int64_t>(v.adc_bits_range.hi)));
  }
  for (double& m : rig.mismatch) {
    m = v.plant_mismatch > 0 ? 1.0 + r->Uniform(-v.plant_mismatch, v.plant_mismatch) : 1.0;
  }
  return rig;
}

DrawnStep DrawStep(Random* r, const StepSpec& s) {
  DrawnStep d;
  // Every draw is made whether the step happens or not, so that the probability of one step
  // does not shift the draws of the others.
  d.present = Chance(r, s.probability);
  d.time_s = Draw(r, s.time_s);
  d.size_cm = Sign(r) * Draw(r, s.size_cm);
  if (!d.present) d = DrawnStep{};
  return d;
}

// The set point after a step from `from`: the drawn sign, else the other, else clamped.
double Stepped(double from, double size, const ParamRange& range) {
  if (size == 0) return from;
  for (double s : {size, -size}) {
    const double to = from + s;
    if (to >= range.lo && to <= range.hi) return to;
  }
  return Clamp(from + size, range.lo, range.hi);
}

void ApplyRig(const DrawnRig& d, plant::Scenario* s) {
  for (plant::SensorOptions& o : s->sim.sensors) {
    if (d.noise_std_cm >= 0) o.noise_std_cm = d.noise_std_cm;
    if (d.adc_bits > 0) o.adc_bits = d.adc_bits;
  }
  if (d.cv1_lag_s >= 0) s->sim.cv1.lag_time_constant_s = d.cv1_lag_s;
  if (d.cv2_lag_s >= 0) s->sim.cv2.lag_time_constant_s = d.cv2_lag_s;
  bool mismatched = false;
  for (double m : d.mismatch) mismatched = mismatched || m != 1.0;
  if (!mismatched) return;
  plant::PlantParameters& p = s->plant;
  for (int i = 0; i < 3; ++i)
    p.tank_area_cm2[static_cast<std::size_t>(i)] *= d.mismatch[static_cast<std::size_t>(i)];
  p.beta12 *= d.mismatch[3];
  p.beta23 *= d.mismatch[4];
  p.beta3 *= d.mismatch[5];
  p.k1_cm3_per_pct_s *= d.mismatch[6];
  p.k2_cm3_per_pct_s *= d.mismatch[7];
  s->plant_file.clear();  // written inline
}

const char* const kMismatchNames[8] = {"A1", "A2", "A3", "beta12", "beta23", "beta3", "k1", "k2"};

}  // namespace

CampaignDraw DrawCampaignScenario(const CampaignSpec& spec, std::uint64_t i) {
  if (i >= static_cast<std::uint64_t>(spec.scenario_count())) {
    throw Error(spec.source, "scenario " + std::to_string(i) +
                                 " does not exist (the campaign has " +
                                 std::to_string(spec.scenario_count()) + ", 0.." +
                                 std::to_string(spec.scenario_count() - 1) + ")");
  }
  CampaignDraw d;
  d.index = i;
  const FaultRunsSpec& f = spec.fault_runs;
  if (i >= static_cast<std::uint64_t>(f.count)) {
    d.day = true;
    d.day_seed = spec.days.seed + (i - static_cast<std::uint64_t>(f.count));
    if (spec.days.vary_rig) {
      Random r(Random::Derive(spec.seed, i));
      d.rig = DrawRig(&r, spec.rig_variation);
    }
    return d;
  }
  const FaultClassSpec& cls = f.classes[i % f.classes.size()];
  d.fault = cls.fault;
  Random r(Random::Derive(spec.seed, i));
  d.rig = DrawRig(&r, spec.rig_variation);
  const double ts = spec.rig.sim.sample_time_s;
  d.onset_s = OnSample(Draw(&r, f.onset_s), ts);
  d.h3_cm = Draw(&r, f.h3_cm);
  d.u2_held_pct = Draw(&r, f.u2_held_pct);
  d.step_before = DrawStep(&r, f.step_before);
  d.step_after = DrawStep(&r, cls.own_step_after ? cls.step_after : f.step_after);
  DrawnDisturbance& dist = d.disturbance;
  dist.present = Chance(&r, f.disturbance.probability);
  dist.drain = Chance(&r, f.disturbance.drain_share);
  dist.tank = static_cast<int>(r.UniformInt(0, 2));
  dist.start_s = Draw(&r, f.disturbance.start_s);
  dist.length_s = Draw(&r, f.disturbance.length_s);
  dist.inflow_cm3_s = Draw(&r, f.disturbance.inflow_cm3_s);
  if (!dist.present) dist = DrawnDisturbance{};
  const int sensor = static_cast<int>(r.UniformInt(0, 2));
  const double sign = Sign(&r);
  const double bias = Draw(&r, f.sensor_bias_cm), drift = Draw(&r, f.sensor_drift_cm_s);
  if (IsSensorFault(d.fault)) d.sensor = sensor;
  if (d.fault == CampaignFault::kSensorBias) d.sensor_value = sign * bias;
  if (d.fault == CampaignFault::kSensorDrift) d.sensor_value = sign * drift;
  d.sim_seed = Random::Derive(r.NextU64(), 0) & kSeedMask;
  return d;
}

plant::Scenario BuildCampaignScenario(const CampaignSpec& spec, const CampaignDraw& d) {
  plant::Scenario s = spec.rig;
  s.source.clear();
  s.events.clear();
  s.control.tracking_time_s = spec.rig.control.tracking_time_s;
  if (d.day) {
    s = RandomFaultFreeDay(spec.rig, spec.days.day, d.day_seed);
    s.sim.seed &= kSeedMask;
    ApplyRig(d.rig, &s);
    s.name = "campaign-" + std::to_string(d.index) + "-day-" + std::to_string(d.day_seed);
    s.description = "Campaign " + spec.source + ", scenario " + std::to_string(d.index) + ": " +
                    DescribeDraw(d) + ".";
    std::string why;
    if (!s.IsValid(&why)) throw Error(s.name, why);
    return s;
  }
  const FaultRunsSpec& f = spec.fault_runs;
  const double ts = s.sim.sample_time_s;
  ApplyRig(d.rig, &s);
  s.name = "campaign-" + std::to_string(d.index) + "-" + CampaignFaultName(d.fault);
  s.description = "Campaign " + spec.source + ", scenario " + std::to_string(d.index) + ": " +
                  DescribeDraw(d) + ".";
  s.sim.seed = d.sim_seed;
  s.duration_s = OnSample(d.onset_s + f.after_onset_s, ts);
  s.control.u2_held_pct = d.u2_held_pct;
  s.initial = plant::InitialCondition{};
  s.iae_from_s = 0;
  double r = d.h3_cm;
  s.control.set_points = {{0.0, r}};
  if (d.step_before.present) {
    r = Stepped(r, d.step_before.size_cm, f.set_point_range_cm);
    s.control.set_points.push_back(
        {OnSample(std::max(ts, d.onset_s - d.step_before.time_s), ts), r});
  }
  if (d.step_after.present) {
    r = Stepped(r, d.step_after.size_cm, f.set_point_range_cm);
    const double t = OnSample(d.onset_s + d.step_after.time_s, ts);
    if (t <= s.control.set_points.back().t_s) {
      s.control.set_points.back().h3_cm = r;  // both at the onset: the later one wins
    } else {
      s.control.set_points.push_back({t, r});
    }
  }
  if (d.disturbance.present) {
    plant::ScenarioEvent on;
    on.index = d.disturbance.tank;
    on.t_s = OnSample(Clamp(d.onset_s + d.disturbance.start_s, 0, s.duration_s), ts);
    plant::ScenarioEvent off = on;
    off.t_s = OnSample(Clamp(on.t_s + d.disturbance.length_s, on.t_s, s.duration_s), ts);
    if (d.disturbance.drain) {
      on.type = off.type = plant::EventType::kDrain;
      on.on = true;
      off.on = false;
    } else {
      on.type = off.type = plant::EventType::kInflow;
      on.q_cm3_s = d.disturbance.inflow_cm3_s;
      off.q_cm3_s = 0;
    }
    s.events.push_back(on);
    if (off.t_s > on.t_s) s.events.push_back(off);
  }
  plant::ScenarioEvent fault;
  fault.t_s = d.onset_s;
  switch (d.fault) {
    case CampaignFault::kStuckAtMinimum:
    case CampaignFault::kStuckAtMaximum:
    case CampaignFault::kStuckAtLastPosition:
    case CampaignFault::kControllerFailure:
      fault.type = plant::EventType::kValveFault;
      fault.valve_fault =
          d.fault == CampaignFault::kStuckAtMinimum        ? plant::ValveFault::kStuckAtMinimum
          : d.fault == CampaignFault::kStuckAtMaximum      ? plant::ValveFault::kStuckAtMaximum
          : d.fault == CampaignFault::kStuckAtLastPosition ? plant::ValveFault::kStuckAtLastPosition
                                                           : plant::ValveFault::kControllerFailure;
      s.events.push_back(fault);
      break;
    case CampaignFault::kSensorBias:
    case CampaignFault::kSensorStuck:
    case CampaignFault::kSensorDrift:
      fault.type = plant::EventType::kSensorFault;
      fault.index = d.sensor;
      fault.sensor_fault = d.fault == CampaignFault::kSensorBias    ? plant::SensorFault::kBias
                           : d.fault == CampaignFault::kSensorStuck ? plant::SensorFault::kStuck
                                                                    : plant::SensorFault::kDrift;
      if (d.fault == CampaignFault::kSensorBias) fault.bias_cm = d.sensor_value;
      if (d.fault == CampaignFault::kSensorDrift) fault.rate_cm_s = d.sensor_value;
      s.events.push_back(fault);
      break;
    case CampaignFault::kNone:
      break;
  }
  // A disturbance and the fault at one time: the fault acts first (events act in file order).
  std::stable_sort(
      s.events.begin(), s.events.end(),
      [](const plant::ScenarioEvent& a, const plant::ScenarioEvent& b) { return a.t_s < b.t_s; });
  std::string why;
  if (!s.IsValid(&why)) throw Error(s.name, why);
  return s;
}

std::string DescribeDraw(const CampaignDraw& d) {
  std::string s;
  auto add = [&s](const std::string& part) { s += (s.empty() ? "" : ", ") + part; };
  if (d.day) {
    add("fault-free day, seed " + std::to_string(d.day_seed));
  } else {
    std::string fault = CampaignFaultName(d.fault);
    if (d.sensor >= 0) fault += " on L" + std::to_string(d.sensor + 1);
    if (d.fault == CampaignFault::kSensorBias)
      fault += " " + FormatSignificant(d.sensor_value, 3) + " cm";
    if (d.fault == CampaignFault::kSensorDrift)
      fault += " " + FormatSignificant(d.sensor_value, 3) + " cm/s";
    add(fault + " at " + FormatShortest(d.onset_s) + " s");
    add("h3 " + FormatSignificant(d.h3_cm, 4) + " cm");
    add("u2 " + FormatSignificant(d.u2_held_pct, 4) + " %");
    if (d.step_before.present) {
      add("step " + FormatSignificant(d.step_before.size_cm, 3) + " cm " +
          FormatSignificant(d.step_before.time_s, 4) + " s before");
    }
    if (d.step_after.present) {
      add("step " + FormatSignificant(d.step_after.size_cm, 3) + " cm " +
          FormatSignificant(d.step_after.time_s, 4) + " s after");
    }
    if (d.disturbance.present) {
      add(std::string(d.disturbance.drain
                          ? "drain"
                          : "inflow " + FormatSignificant(d.disturbance.inflow_cm3_s, 3) +
                                " cm^3/s") +
          " in tank " + std::to_string(d.disturbance.tank + 1) + " from " +
          FormatSignificant(d.disturbance.start_s, 4) + " s for " +
          FormatSignificant(d.disturbance.length_s, 4) + " s (relative to the onset)");
    }
  }
  if (d.rig.noise_std_cm >= 0) add("noise " + FormatSignificant(d.rig.noise_std_cm, 3) + " cm");
  if (d.rig.cv1_lag_s >= 0) add("CV1 lag " + FormatSignificant(d.rig.cv1_lag_s, 3) + " s");
  if (d.rig.cv2_lag_s >= 0) add("CV2 lag " + FormatSignificant(d.rig.cv2_lag_s, 3) + " s");
  if (d.rig.adc_bits > 0) add(std::to_string(d.rig.adc_bits) + "-bit ADC");
  double worst = 0;
  for (double m : d.rig.mismatch) worst = std::max(worst, std::fabs(m - 1));
  if (worst > 0) add("plant mismatch up to " + FormatSignificant(100 * worst, 3) + " %");
  return s;
}

CampaignDraw::Continuous CampaignDraw::GetContinuous(const CampaignSpec& spec) const {
  Continuous c;
  auto add = [&c](const char* name, double x, const ParamRange& r) {
    if (r.fixed()) return;
    c.names.push_back(name);
    c.x.push_back(Clamp(x, r.lo, r.hi));
    c.lo.push_back(r.lo);
    c.hi.push_back(r.hi);
  };
  if (day) return c;
  const FaultRunsSpec& f = spec.fault_runs;
  const RigVariationSpec& v = spec.rig_variation;
  add("onset_s", onset_s, f.onset_s);
  add("h3_cm", h3_cm, f.h3_cm);
  add("u2_held_pct", u2_held_pct, f.u2_held_pct);
  const FaultClassSpec& cls = f.classes[index % f.classes.size()];
  if (step_before.present) {
    add("step_before.lead_s", step_before.time_s, f.step_before.time_s);
    add("step_before.size_cm", std::fabs(step_before.size_cm), f.step_before.size_cm);
  }
  if (step_after.present) {
    const StepSpec& sa = cls.own_step_after ? cls.step_after : f.step_after;
    add("step_after.delay_s", step_after.time_s, sa.time_s);
    add("step_after.size_cm", std::fabs(step_after.size_cm), sa.size_cm);
  }
  if (disturbance.present) {
    add("disturbance.start_s", disturbance.start_s, f.disturbance.start_s);
    add("disturbance.length_s", disturbance.length_s, f.disturbance.length_s);
    if (!disturbance.drain) {
      add("disturbance.inflow_cm3_s", disturbance.inflow_cm3_s, f.disturbance.inflow_cm3_s);
    }
  }
  if (fault == CampaignFault::kSensorBias)
    add("sensor_bias_cm", std::fabs(sensor_value), f.sensor_bias_cm);
  if (fault == CampaignFault::kSensorDrift)
    add("sensor_drift_cm_s", std::fabs(sensor_value), f.sensor_drift_cm_s);
  if (v.noise) add("noise_std_cm", rig.noise_std_cm, v.noise_std_cm);
  if (v.cv1_lag) add("cv1_lag_s", rig.cv1_lag_s, v.cv1_lag_s);
  if (v.cv2_lag) add("cv2_lag_s", rig.cv2_lag_s, v.cv2_lag_s);
  if (v.plant_mismatch > 0) {
    const ParamRange m{1 - v.plant_mismatch, 1 + v.plant_mismatch};
    for (std::size_t k = 0; k < rig.mismatch.size(); ++k)
      add(kMismatchNames[k], rig.mismatch[k], m);
  }
  return c;
}

void CampaignDraw::SetContinuous(const CampaignSpec& spec, const std::vector<double>& x) {
  const Continuous c = GetContinuous(spec);
  if (x.size() != c.x.size()) throw Error("worst-case search", "wrong parameter count");
  const double ts = spec.rig.sim.sample_time_s;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::string& n = c.names[k];
    const double v = Clamp(x[k], c.lo[k], c.hi[k]);
    auto signed_as = [v](double old) { return old < 0 ? -v : v; };
    if (n == "onset_s") onset_s = OnSample(v, ts);
    if (n == "h3_cm") h3_cm = v;
    if (n == "u2_held_pct") u2_held_pct = v;
    if (n == "step_before.lead_s") step_before.time_s = v;
    if (n == "step_before.size_cm") step_before.size_cm = signed_as(step_before.size_cm);
    if (n == "step_after.delay_s") step_after.time_s = v;
    if (n == "step_after.size_cm") step_after.size_cm = signed_as(step_after.size_cm);
    if (n == "disturbance.start_s") disturbance.start_s = v;
    if (n == "disturbance.length_s") disturbance.length_s = v;
    if (n == "disturbance.inflow_cm3_s") disturbance.inflow_cm3_s = v;
    if (n == "sensor_bias_cm" || n == "sensor_drift_cm_s") sensor_value = signed_as(sensor_value);
    if (n == "noise_std_cm") rig.noise_std_cm = v;
    if (n == "cv1_lag_s") rig.cv1_lag_s = v;
    if (n == "cv2_lag_s") rig.cv2_lag_s = v;
    for (std::size_t m = 0; m < rig.mismatch.size(); ++m) {
      if (n == kMismatchNames[m]) rig.mismatch[m] = v;
    }
  }
}

}  // namespace anfis::validation
