#include "anfis/core/fdi/fdi_config.h"

#include <cstdint>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"

namespace anfis {

namespace {

using nlohmann::ordered_json;

constexpr long long kMaxCount = 0xffffffffLL;  // persistence and hold-off counters are 32-bit

std::uint32_t Count(const JsonCursor& c) {
  return static_cast<std::uint32_t>(c.IntegerInRange(0, kMaxCount));
}

runtime::StateFeedbackConfig<double> ReadController(const JsonCursor& c, double sample_time_s) {
  c.RequireObject();
  c.RejectUnknownKeys({"k", "k_i", "u_min_pct", "u_max_pct", "tracking_time_s"});
  runtime::StateFeedbackConfig<double> out{};
  const std::vector<double> k = c["k"].NumberArray(3);
  for (int i = 0; i < 3; ++i) out.gains.k[i] = k[static_cast<size_t>(i)];
  out.gains.k_i = c["k_i"].Number();
  out.sample_time_s = sample_time_s;
  out.u_min_pct = c.Has("u_min_pct") ? c["u_min_pct"].NumberInRange(0, 100) : 0.0;
  out.u_max_pct = c.Has("u_max_pct") ? c["u_max_pct"].NumberInRange(0, 100) : 100.0;
  if (!(out.u_min_pct < out.u_max_pct)) {
    c["u_max_pct"].Fail("must be > u_min_pct (" + std::to_string(out.u_min_pct) + ")");
  }
  out.tracking_time_s = c.Has("tracking_time_s") ? c["tracking_time_s"].NonNegativeNumber() : 0.0;
  return out;
}

ordered_json ControllerJson(const runtime::StateFeedbackConfig<double>& c) {
  ordered_json j;
  j["k"] = {c.gains.k[0], c.gains.k[1], c.gains.k[2]};
  j["k_i"] = c.gains.k_i;
  j["u_min_pct"] = c.u_min_pct;
  j["u_max_pct"] = c.u_max_pct;
  j["tracking_time_s"] = c.tracking_time_s;
  return j;
}

void ReadSensorAlarms(const JsonCursor& c, runtime::SensorAlarmConfig<double>* out) {
  c.RequireObject();
  c.RejectUnknownKeys({"thresholds", "persistence_samples", "hold_off_samples"});
  const JsonCursor rows = c["thresholds"];
  if (rows.Size() != 3)
    rows.Fail("must hold 3 rows (states 1-3), found " + std::to_string(rows.Size()));
  for (size_t i = 0; i < 3; ++i) {
    const JsonCursor row = rows[i];
    if (row.Size() != 3) row.Fail("must hold 3 thresholds (eta_1i, eta_2i, eta_3i)");
    for (size_t m = 0; m < 3; ++m) out->threshold[i][m] = row[m].PositiveNumber();
  }
  out->persistence = Count(c["persistence_samples"]);
  out->hold_off = Count(c["hold_off_samples"]);
}

void ReadMmo(const JsonCursor& c, runtime::FdiParameters<double>* p) {
  c.RequireObject();
  c.RejectUnknownKeys({"observers", "thresholds_cm", "f_u", "exclusive", "rewind_samples",
                       "offset_correction", "elimination", "c_min_move_pct",
                       "c_min_control_error_cm", "separation_cm"});
  const JsonCursor names = c["observers"];
  if (names.Size() != 3) names.Fail("must name 3 observers (the MMOs of states 1, 2, 3)");
  const JsonCursor thresholds = c["thresholds_cm"];
  if (thresholds.Size() != 3) thresholds.Fail("must hold 3 objects (one per MMO)");
  for (size_t i = 0; i < 3; ++i) {
    const std::string name = names[i].String();
    const int slot = FdiObserverSlot(name);
    if (slot < 0) names[i].Fail("\"" + name + "\" is not one of x12, x13, x21, x23, x31, x32");
    for (size_t j = 0; j < i; ++j) {
      if (p->mmo_observer[j] == slot)
        names[i].Fail("\"" + name + "\" is already MMO " + std::to_string(j + 1));
    }
    p->mmo_observer[i] = static_cast<std::uint8_t>(slot);
    const JsonCursor t = thresholds[i];
    t.RequireObject();
    t.RejectUnknownKeys({"a", "b", "c", "u"});
    p->mmo_thresholds[i] = {t["a"].PositiveNumber(), t["b"].PositiveNumber(),
                            t["c"].PositiveNumber(), t["u"].PositiveNumber()};
  }
  const std::string f_u = c.Has("f_u") ? c["f_u"].Choice({"paper", "residual"}) : "residual";
  p->fu_mode = f_u == "paper" ? runtime::FuMode::kPaper : runtime::FuMode::kResidual;
  p->exclusive = c.BoolOr("exclusive", true);
  p->mmo_offset_correction = c.BoolOr("offset_correction", true);
  p->mmo_elimination = c.BoolOr("elimination", true);
  p->c_min_move_pct = c.Has("c_min_move_pct") ? c["c_min_move_pct"].NumberInRange(0, 100) : 0.0;
  p->c_min_control_error_cm =
      c.Has("c_min_control_error_cm") ? c["c_min_control_error_cm"].NonNegativeNumber() : 0.0;
  p->mmo_separation_cm = c.Has("separation_cm") ? c["separation_cm"].NonNegativeNumber() : 0.0;
  p->mmo_rewind_samples =
      static_cast<std::uint32_t>(c["rewind_samples"].IntegerInRange(0, kFdiMaxRewindSamples));
}

}  // namespace

const std::array<std::string, 6>& FdiObserverNames() {
  static const std::array<std::string, 6> names = {"x12", "x13", "x21", "x23", "x31", "x32"};
  return names;
}

int FdiObserverSlot(const std::string& name) {
  for (size_t s = 0; s < FdiObserverNames().size(); ++s) {
    if (FdiObserverNames()[s] == name) return static_cast<int>(s);
  }
  return -1;
}

FdiConfig ParseFdiConfig(const std::string& text, const std::string& source) {
  const JsonCursor root = JsonCursor::Parse(text, source);
  root.RequireObject();
  root.RejectUnknownKeys({"schema", "description", "sample_time_s", "band_cm", "sensor_alarms",
                          "actuator_detection", "mmo", "live_zero", "confirmation", "control",
                          "reconfiguration", "calibration"});
  const std::string schema = root["schema"].String();
  if (schema != kFdiConfigSchema) {
    root["schema"].Fail("expected \"" + std::string(kFdiConfigSchema) + "\", found \"" + schema +
                        "\"");
  }
  FdiConfig out;
  out.source = source;
  out.description = root.StringOr("description", "");
  out.sample_time_s = root["sample_time_s"].PositiveNumber();
  runtime::FdiParameters<double>& p = out.params;

  if (root.Has("band_cm")) {
    const std::vector<double> band = root["band_cm"].NumberArray(2);
    if (!(band[0] < band[1])) root["band_cm"].Fail("needs min < max");
    out.band_min_cm = band[0];
    out.band_max_cm = band[1];
  }
  ReadSensorAlarms(root["sensor_alarms"], &p.sensor_alarms);

  const JsonCursor act = root["actuator_detection"];
  act.RequireObject();
  act.RejectUnknownKeys({"function", "eta_a_threshold", "persistence_samples", "hold_off_samples",
                         "rearm_samples", "onset_fraction"});
  const std::string function =
      act.Has("function") ? act["function"].Choice({"paper", "tank1_residual"}) : "paper";
  p.detection = function == "paper" ? runtime::DetectionFunction::kPaper
                                    : runtime::DetectionFunction::kTank1Residual;
  p.onset_fraction = act.Has("onset_fraction") ? act["onset_fraction"].NumberInRange(0, 1) : 0.1;
  p.actuator.eta_a_threshold = act["eta_a_threshold"].PositiveNumber();
  p.actuator.persistence = Count(act["persistence_samples"]);
  p.actuator.hold_off = Count(act["hold_off_samples"]);
  p.rearm_samples = act.Has("rearm_samples") ? Count(act["rearm_samples"]) : 0;

  ReadMmo(root["mmo"], &p);

  const JsonCursor lz = root["live_zero"];
  lz.RequireObject();
  lz.RejectUnknownKeys({"enabled", "threshold_ma", "persistence_samples"});
  p.live_zero_enabled = lz["enabled"].Bool();
  p.live_zero.live_zero_ma = lz["threshold_ma"].NumberInRange(0.0, 4.0);
  p.live_zero.persistence = Count(lz["persistence_samples"]);

  const JsonCursor conf = root["confirmation"];
  conf.RequireObject();
  conf.RejectUnknownKeys({"persistence_samples", "hold_off_samples", "required_mmos"});
  p.confirmation.persistence = Count(conf["persistence_samples"]);
  p.confirmation.hold_off = Count(conf["hold_off_samples"]);
  p.confirmation.required_mmos =
      conf.Has("required_mmos")
          ? static_cast<std::uint32_t>(conf["required_mmos"].IntegerInRange(1, 3))
          : 3;

  const JsonCursor control = root["control"];
  control.RequireObject();
  control.RejectUnknownKeys({"u1", "u2", "u2_held_pct"});
  p.u1_control = ReadController(control["u1"], out.sample_time_s);
  p.u2_control = ReadController(control["u2"], out.sample_time_s);
  p.u2_held_pct = control["u2_held_pct"].NumberInRange(0, 100);

  const JsonCursor reconf = root["reconfiguration"];
  reconf.RequireObject();
  reconf.RejectUnknownKeys({"on_actuator_alarm", "on_sensor_alarm"});
  p.reconfigure_on_alarm = reconf["on_actuator_alarm"].Bool();
  p.sensor_reconfiguration = reconf["on_sensor_alarm"].Bool();

  if (root.Has("calibration")) {
    root["calibration"].RequireObject();
    out.calibration = root["calibration"].raw();
  }
  return out;
}

FdiConfig LoadFdiConfig(const std::string& path) { return ParseFdiConfig(ReadFile(path), path); }

ordered_json FdiConfigJson(const FdiConfig& c) {
  const runtime::FdiParameters<double>& p = c.params;
  ordered_json j;
  j["schema"] = kFdiConfigSchema;
  j["description"] = c.description;
  j["sample_time_s"] = c.sample_time_s;
  j["band_cm"] = {c.band_min_cm, c.band_max_cm};
  ordered_json rows = ordered_json::array();
  for (const auto& row : p.sensor_alarms.threshold) rows.push_back({row[0], row[1], row[2]});
  j["sensor_alarms"] = {{"thresholds", rows},
                        {"persistence_samples", p.sensor_alarms.persistence},
                        {"hold_off_samples", p.sensor_alarms.hold_off}};
  j["actuator_detection"] = {
      {"function", p.detection == runtime::DetectionFunction::kPaper ? "paper" : "tank1_residual"},
      {"eta_a_threshold", p.actuator.eta_a_threshold},
      {"persistence_samples", p.actuator.persistence},
      {"hold_off_samples", p.actuator.hold_off},
      {"rearm_samples", p.rearm_samples},
      {"onset_fraction", p.onset_fraction}};
  ordered_json names = ordered_json::array(), thresholds = ordered_json::array();
  for (int i = 0; i < 3; ++i) {
    names.push_back(FdiObserverNames()[p.mmo_observer[i]]);
    const auto& t = p.mmo_thresholds[i];
    thresholds.push_back({{"a", t.gamma_a}, {"b", t.gamma_b}, {"c", t.gamma_c}, {"u", t.gamma_u}});
  }
  j["mmo"] = {{"observers", names},
              {"thresholds_cm", thresholds},
              {"f_u", p.fu_mode == runtime::FuMode::kPaper ? "paper" : "residual"},
              {"exclusive", p.exclusive},
              {"offset_correction", p.mmo_offset_correction},
              {"elimination", p.mmo_elimination},
              {"c_min_move_pct", p.c_min_move_pct},
              {"c_min_control_error_cm", p.c_min_control_error_cm},
              {"separation_cm", p.mmo_separation_cm},
              {"rewind_samples", p.mmo_rewind_samples}};
  j["live_zero"] = {{"enabled", p.live_zero_enabled},
                    {"threshold_ma", p.live_zero.live_zero_ma},
                    {"persistence_samples", p.live_zero.persistence}};
  j["confirmation"] = {{"persistence_samples", p.confirmation.persistence},
                       {"hold_off_samples", p.confirmation.hold_off},
                       {"required_mmos", p.confirmation.required_mmos}};
  j["control"] = {{"u1", ControllerJson(p.u1_control)},
                  {"u2", ControllerJson(p.u2_control)},
                  {"u2_held_pct", p.u2_held_pct}};
  j["reconfiguration"] = {{"on_actuator_alarm", p.reconfigure_on_alarm},
                          {"on_sensor_alarm", p.sensor_reconfiguration}};
  j["calibration"] = ordered_json::parse(c.calibration.dump());
  return j;
}

void SaveFdiConfig(const FdiConfig& config, const std::string& path) {
  WriteFileAtomically(path, DumpJson(FdiConfigJson(config)));
}

}  // namespace anfis
