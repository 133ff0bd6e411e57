#include "anfis/validation/campaign_spec.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"

namespace anfis::validation {

namespace {

const CampaignFault kAllFaults[kCampaignFaultCount] = {
    CampaignFault::kStuckAtMinimum,      CampaignFault::kStuckAtMaximum,
    CampaignFault::kStuckAtLastPosition, CampaignFault::kControllerFailure,
    CampaignFault::kSensorBias,          CampaignFault::kSensorStuck,
    CampaignFault::kSensorDrift,         CampaignFault::kNone};

CampaignFault ParseFault(const JsonCursor& c) {
  const std::string name =
      c.Choice({"stuck_at_minimum", "stuck_at_maximum", "stuck_at_last_position",
                "controller_failure", "sensor_bias", "sensor_stuck", "sensor_drift", "none"});
  for (CampaignFault f : kAllFaults) {
    if (name == CampaignFaultName(f)) return f;
  }
  return CampaignFault::kNone;
}

// A number, or [lo, hi] with lo <= hi, each inside [min, max].
ParamRange ParseRange(const JsonCursor& c, double min, double max) {
  ParamRange r;
  if (c.raw().is_array()) {
    if (c.Size() != 2) c.Fail("expected a number or a pair [lo, hi]");
    r.lo = c[0].NumberInRange(min, max);
    r.hi = c[1].NumberInRange(min, max);
    if (r.hi < r.lo) c.Fail("[lo, hi] needs lo <= hi");
  } else {
    r.lo = r.hi = c.NumberInRange(min, max);
  }
  return r;
}

void ParseRangeOr(const JsonCursor& parent, const char* key, double min, double max,
                  ParamRange* r) {
  if (parent.Has(key)) *r = ParseRange(parent[key], min, max);
}

// The member `key` when the spec has it, else the object: where an error about it points.
JsonCursor At(const JsonCursor& j, const char* key) { return j.Has(key) ? j[key] : j; }

StepSpec ParseStep(const JsonCursor& j, const char* time_key) {
  j.RequireObject();
  j.RejectUnknownKeys({"probability", time_key, "size_cm"});
  StepSpec s;
  s.probability = j["probability"].NumberInRange(0, 1);
  s.time_s = ParseRange(j[time_key], 0, 86400);
  ParseRangeOr(j, "size_cm", 0, 50, &s.size_cm);
  return s;
}

DisturbanceSpec ParseDisturbance(const JsonCursor& j) {
  j.RequireObject();
  j.RejectUnknownKeys({"probability", "start_s", "length_s", "inflow_cm3_s", "drain_share"});
  DisturbanceSpec d;
  d.probability = j["probability"].NumberInRange(0, 1);
  d.start_s = ParseRange(j["start_s"], -86400, 86400);
  ParseRangeOr(j, "length_s", 1, 86400, &d.length_s);
  ParseRangeOr(j, "inflow_cm3_s", 0, 1000, &d.inflow_cm3_s);
  if (j.Has("drain_share")) d.drain_share = j["drain_share"].NumberInRange(0, 1);
  return d;
}

FaultRunsSpec ParseFaultRuns(const JsonCursor& j, const plant::Scenario& rig) {
  j.RequireObject();
  j.RejectUnknownKeys({"count", "classes", "onset_s", "after_onset_s", "h3_cm",
                       "set_point_range_cm", "u2_held_pct", "step_before", "step_after",
                       "disturbance", "sensor_bias_cm", "sensor_drift_cm_s"});
  FaultRunsSpec f;
  f.count = static_cast<int>(j["count"].IntegerInRange(0, 10000000));
  const JsonCursor classes = j["classes"];
  if (classes.Size() == 0) classes.Fail("needs at least one class");
  for (size_t i = 0; i < classes.Size(); ++i) {
    const JsonCursor c = classes[i];
    FaultClassSpec cs;
    if (c.raw().is_object()) {
      c.RejectUnknownKeys({"fault", "step_after"});
      cs.fault = ParseFault(c["fault"]);
      if (c.Has("step_after")) {
        cs.own_step_after = true;
        cs.step_after = ParseStep(c["step_after"], "delay_s");
      }
    } else {
      cs.fault = ParseFault(c);
    }
    f.classes.push_back(cs);
  }
  const double height = rig.plant.tank_height_cm;
  ParseRangeOr(j, "onset_s", 0, 86400, &f.onset_s);
  if (j.Has("after_onset_s")) f.after_onset_s = j["after_onset_s"].NumberInRange(1, 86400);
  ParseRangeOr(j, "h3_cm", 1e-3, height, &f.h3_cm);
  f.set_point_range_cm = f.h3_cm;
  ParseRangeOr(j, "set_point_range_cm", 1e-3, height, &f.set_point_range_cm);
  if (f.h3_cm.lo < f.set_point_range_cm.lo || f.h3_cm.hi > f.set_point_range_cm.hi) {
    At(j, "h3_cm").Fail("the operating points must lie inside set_point_range_cm");
  }
  ParseRangeOr(j, "u2_held_pct", 0, 100, &f.u2_held_pct);
  if (j.Has("step_before")) f.step_before = ParseStep(j["step_before"], "lead_s");
  if (j.Has("step_after")) f.step_after = ParseStep(j["step_after"], "delay_s");
  if (j.Has("disturbance")) f.disturbance = ParseDisturbance(j["disturbance"]);
  ParseRangeOr(j, "sensor_bias_cm", 0, height, &f.sensor_bias_cm);
  ParseRangeOr(j, "sensor_drift_cm_s", 0, 10, &f.sensor_drift_cm_s);
  for (const FaultClassSpec& c : f.classes) {
    const StepSpec& s = c.own_step_after ? c.step_after : f.step_after;
    if (s.time_s.hi >= f.after_onset_s) {
      At(j, "after_onset_s")
          .Fail("a step after the onset (up to " + FormatShortest(s.time_s.hi) +
                " s) must come before the end of the run");
    }
  }
  if (f.step_before.time_s.hi > f.onset_s.lo) {
    j["step_before"].Fail("lead_s may reach " + FormatShortest(f.step_before.time_s.hi) +
                          " s, more than the earliest onset (" + FormatShortest(f.onset_s.lo) +
                          " s)");
  }
  return f;
}

RigVariationSpec ParseRigVariation(const JsonCursor& j) {
  j.RequireObject();
  j.RejectUnknownKeys({"noise_std_cm", "cv1_lag_s", "cv2_lag_s", "adc_bits", "plant_mismatch"});
  RigVariationSpec r;
  if ((r.noise = j.Has("noise_std_cm"))) r.noise_std_cm = ParseRange(j["noise_std_cm"], 0, 10);
  if ((r.cv1_lag = j.Has("cv1_lag_s"))) r.cv1_lag_s = ParseRange(j["cv1_lag_s"], 0, 600);
  if ((r.cv2_lag = j.Has("cv2_lag_s"))) r.cv2_lag_s = ParseRange(j["cv2_lag_s"], 0, 600);
  if ((r.adc_bits = j.Has("adc_bits"))) {
    r.adc_bits_range = ParseRange(j["adc_bits"], 1, 24);
    if (r.adc_bits_range.lo != std::floor(r.adc_bits_range.lo) ||
        r.adc_bits_range.hi != std::floor(r.adc_bits_range.hi)) {
      j["adc_bits"].Fail("ADC bits are whole numbers");
    }
  }
  if (j.Has("plant_mismatch")) r.plant_mismatch = j["plant_mismatch"].NumberInRange(0, 0.5);
  return r;
}

int WholeNumber(const JsonCursor& c) { return static_cast<int>(c.IntegerInRange(0, 100000)); }

FaultFreeDaysSpec ParseDays(const JsonCursor& j, const plant::Scenario& rig) {
  j.RequireObject();
  j.RejectUnknownKeys({"count", "seed", "hours", "vary_rig", "first_set_point_cm", "set_point_cm",
                       "set_point_every_min", "first_disturbance_after_s", "disturbance_gap_min",
                       "disturbance_length_min", "inflow_levels_cm3_s", "end_margin_s"});
  FaultFreeDaysSpec d;
  d.count = static_cast<int>(j["count"].IntegerInRange(0, 10000000));
  if (j.Has("seed")) {
    d.seed = static_cast<std::uint64_t>(j["seed"].IntegerInRange(0, 9007199254740991LL / 2));
  }
  d.day.duration_s = 3600.0 * j["hours"].NumberInRange(0.1, 24 * 365);
  d.vary_rig = j.BoolOr("vary_rig", false);
  RandomDayOptions& o = d.day;
  o.first_set_point_cm = j.NumberOr("first_set_point_cm", o.first_set_point_cm);
  auto int_pair = [&j](const char* key, int* lo, int* hi) {
    if (!j.Has(key)) return;
    const JsonCursor c = j[key];
    if (c.Size() != 2) c.Fail("expected a pair [lo, hi] of whole numbers");
    *lo = WholeNumber(c[0]);
    *hi = WholeNumber(c[1]);
  };
  int_pair("set_point_cm", &o.set_point_min_cm, &o.set_point_max_cm);
  int_pair("set_point_every_min", &o.set_point_every_lo_min, &o.set_point_every_hi_min);
  int_pair("disturbance_gap_min", &o.disturbance_gap_lo_min, &o.disturbance_gap_hi_min);
  int_pair("disturbance_length_min", &o.disturbance_length_lo_min, &o.disturbance_length_hi_min);
  o.first_disturbance_after_s =
      j.NumberOr("first_disturbance_after_s", o.first_disturbance_after_s);
  o.end_margin_s = j.NumberOr("end_margin_s", o.end_margin_s);
  if (j.Has("inflow_levels_cm3_s")) o.inflow_levels_cm3_s = j["inflow_levels_cm3_s"].NumberArray(0);
  std::string why;
  if (!o.IsValid(&why)) j.Fail(why);
  if (d.count > 0) {
    try {
      (void)RandomFaultFreeDay(rig, o, d.seed);
    } catch (const Error& e) {
      j.Fail("no random day on this rig: " + e.where() + ": " + e.what_only());
    }
  }
  return d;
}

ClassCriteria ParseClassCriteria(const JsonCursor& j) {
  j.RequireObject();
  j.RejectUnknownKeys({"min_detection_rate", "min_identification_rate", "max_p95_alarm_delay_s"});
  ClassCriteria c;
  if (j.Has("min_detection_rate"))
    c.min_detection_rate = j["min_detection_rate"].NumberInRange(0, 1);
  if (j.Has("min_identification_rate"))
    c.min_identification_rate = j["min_identification_rate"].NumberInRange(0, 1);
  if (j.Has("max_p95_alarm_delay_s"))
    c.max_p95_alarm_delay_s = j["max_p95_alarm_delay_s"].NonNegativeNumber();
  return c;
}

CampaignCriteria ParseCriteria(const JsonCursor& j) {
  j.RequireObject();
  j.RejectUnknownKeys({"classes", "max_false_alarms_per_1000h", "min_overall_identification_rate"});
  CampaignCriteria c;
  if (j.Has("classes")) {
    const JsonCursor classes = j["classes"];
    classes.RequireObject();
    for (auto it = classes.raw().begin(); it != classes.raw().end(); ++it) {
      const JsonCursor one = classes[it.key()];
      bool known = false;
      for (int k = 0; k < kCampaignFaultCount; ++k) {
        if (it.key() == CampaignFaultName(kAllFaults[k])) {
          c.per_class[k] = ParseClassCriteria(one);
          known = true;
        }
      }
      if (!known) one.Fail("not a fault class");
    }
  }
  if (j.Has("max_false_alarms_per_1000h"))
    c.max_false_alarms_per_1000h = j["max_false_alarms_per_1000h"].NonNegativeNumber();
  if (j.Has("min_overall_identification_rate"))
    c.min_overall_identification_rate = j["min_overall_identification_rate"].NumberInRange(0, 1);
  return c;
}

}  // namespace

const char* CampaignFaultName(CampaignFault f) {
  switch (f) {
    case CampaignFault::kStuckAtMinimum:
      return "stuck_at_minimum";
    case CampaignFault::kStuckAtMaximum:
      return "stuck_at_maximum";
    case CampaignFault::kStuckAtLastPosition:
      return "stuck_at_last_position";
    case CampaignFault::kControllerFailure:
      return "controller_failure";
    case CampaignFault::kSensorBias:
      return "sensor_bias";
    case CampaignFault::kSensorStuck:
      return "sensor_stuck";
    case CampaignFault::kSensorDrift:
      return "sensor_drift";
    case CampaignFault::kNone:
      return "none";
  }
  return "unknown";
}

bool IsSensorFault(CampaignFault f) {
  return f == CampaignFault::kSensorBias || f == CampaignFault::kSensorStuck ||
         f == CampaignFault::kSensorDrift;
}

bool IsValveFault(CampaignFault f) { return !IsSensorFault(f) && f != CampaignFault::kNone; }

std::string Fingerprint(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

CampaignSpec LoadCampaignSpec(const std::string& path) {
  const std::string text = ReadFile(path);
  const JsonCursor root = JsonCursor::Parse(text, path);
  root.RequireObject();
  root.RejectUnknownKeys({"schema", "description", "models", "fdi", "rig", "seed", "rig_variation",
                          "fault_runs", "fault_free_days", "criteria"});
  const std::string schema = root["schema"].String();
  if (schema != kCampaignSpecSchema) {
    root["schema"].Fail("expected \"" + std::string(kCampaignSpecSchema) + "\", found \"" + schema +
                        "\"");
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  auto resolve = [&dir](const std::string& p) {
    return (dir / std::filesystem::path(p)).lexically_normal().string();
  };
  CampaignSpec spec;
  spec.source = path;
  spec.fingerprint = Fingerprint(text);
  spec.description = root.StringOr("description", "");
  spec.models_dir = resolve(root["models"].String());
  spec.fdi_path = resolve(root["fdi"].String());
  spec.rig_path = resolve(root["rig"].String());
  try {
    spec.rig = plant::LoadScenario(spec.rig_path);
  } catch (const Error& e) {
    throw Error(root["rig"].where() + ": " + e.where(), e.what_only());
  }
  if (spec.rig.control.mode != plant::ControlMode::kClosedLoop) {
    root["rig"].Fail("\"" + spec.rig_path + "\" is not a closed-loop scenario");
  }
  spec.seed = static_cast<std::uint64_t>(root["seed"].IntegerInRange(0, 9007199254740991LL));
  if (root.Has("rig_variation")) spec.rig_variation = ParseRigVariation(root["rig_variation"]);
  if (root.Has("fault_runs")) spec.fault_runs = ParseFaultRuns(root["fault_runs"], spec.rig);
  if (root.Has("fault_free_days")) spec.days = ParseDays(root["fault_free_days"], spec.rig);
  if (spec.scenario_count() == 0) root.Fail("the campaign has no fault run and no day");
  if (root.Has("criteria")) spec.criteria = ParseCriteria(root["criteria"]);
  if (root.Has("noise_false_alarm_rate")) {
    spec.noise_false_alarm_rate = root["noise_false_alarm_rate"].NumberInRange(1e-15, 0.5);
    if (!(spec.noise_false_alarm_rate > 0)) root["noise_false_alarm_rate"].Fail("must be > 0");
  }
  return spec;
}

}  // namespace anfis::validation
