#include "anfis/validation/campaign_results.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/validation/campaign_spec.h"

namespace anfis::validation {

namespace {

using Json = nlohmann::ordered_json;

Json Time(double t) { return t < 0 ? Json(nullptr) : Json(t); }

Json HeaderJson(const CampaignResultsHeader& h) {
  Json j;
  j["schema"] = kCampaignResultsSchema;
  j["spec"] = h.spec;
  j["spec_fingerprint"] = h.spec_fingerprint;
  j["models_fingerprint"] = h.models_fingerprint;
  j["fdi_fingerprint"] = h.fdi_fingerprint;
  j["fdi_code"] = h.fdi_code;
  j["scenarios"] = h.scenarios;
  j["shard"] = std::to_string(h.shard) + "/" + std::to_string(h.shards);
  return j;
}

// Reads one line's JSON; every failure names file:line.
class LineReader {
 public:
  LineReader(const std::string& path, int line, const nlohmann::json& j)
      : where_(path + ":" + std::to_string(line)), j_(j) {}
  [[noreturn]] void Fail(const std::string& what) const { throw Error(where_, what); }
  const nlohmann::json& At(const char* key) const {
    if (!j_.is_object() || !j_.contains(key)) Fail(std::string("missing \"") + key + "\"");
    return j_.at(key);
  }
  double Number(const char* key) const {
    const nlohmann::json& v = At(key);
    if (!v.is_number()) Fail(std::string("\"") + key + "\" is not a number");
    return v.get<double>();
  }
  double TimeOrNull(const char* key) const {
    const nlohmann::json& v = At(key);
    if (v.is_null()) return -1;
    if (!v.is_number() || v.get<double>() < 0)
      Fail(std::string("\"") + key + "\" is not a time >= 0 or null");
    return v.get<double>();
  }
  std::int64_t Integer(const char* key) const {
    const nlohmann::json& v = At(key);
    if (!v.is_number_integer()) Fail(std::string("\"") + key + "\" is not an integer");
    return v.get<std::int64_t>();
  }
  bool Bool(const char* key) const {
    const nlohmann::json& v = At(key);
    if (!v.is_boolean()) Fail(std::string("\"") + key + "\" is not true or false");
    return v.get<bool>();
  }
  std::string String(const char* key) const {
    const nlohmann::json& v = At(key);
    if (!v.is_string()) Fail(std::string("\"") + key + "\" is not a string");
    return v.get<std::string>();
  }
  CampaignAlarm Alarm(const nlohmann::json& v) const {
    if (!v.is_string()) Fail("an alarm is not a string");
    try {
      return ParseCampaignAlarm(v.get<std::string>());
    } catch (const Error& e) {
      Fail(e.what_only());
    }
  }

 private:
  std::string where_;
  const nlohmann::json& j_;
};

CampaignFault ParseFaultName(const LineReader& r, const std::string& name) {
  for (int k = 0; k < kCampaignFaultCount; ++k) {
    if (name == CampaignFaultName(static_cast<CampaignFault>(k)))
      return static_cast<CampaignFault>(k);
  }
  r.Fail("\"" + name + "\" is not a fault class");
}

CampaignRecord ParseRecord(const LineReader& r) {
  CampaignRecord c;
  c.index = static_cast<std::uint64_t>(r.Integer("i"));
  c.day = r.Bool("day");
  if (c.day) c.day_seed = static_cast<std::uint64_t>(r.Integer("day_seed"));
  c.fault = ParseFaultName(r, r.String("class"));
  const nlohmann::json& sensor = r.At("sensor");
  if (!sensor.is_null()) {
    if (!sensor.is_number_integer() || sensor.get<int>() < 1 || sensor.get<int>() > 3) {
      r.Fail("\"sensor\" is not 1, 2, 3 or null");
    }
    c.sensor = sensor.get<int>() - 1;
  }
  c.onset_s = r.TimeOrNull("onset_s");
  c.duration_s = r.Number("duration_s");
  c.h3_cm = r.Number("h3_cm");
  c.f_act_s = r.TimeOrNull("f_act_s");
  c.identified_s = r.TimeOrNull("identified_s");
  c.alarm = r.Alarm(r.At("alarm"));
  c.alarm_s = r.TimeOrNull("alarm_s");
  c.reconfigured_s = r.TimeOrNull("reconfigured_s");
  c.overflow = r.Bool("overflow");
  c.settle_s = r.TimeOrNull("settle_s");
  c.iae_cm_s = r.Number("iae_cm_s");
  c.fault_free_h = r.Number("fault_free_h");
  const nlohmann::json& fa = r.At("false_alarms");
  if (!fa.is_array()) r.Fail("\"false_alarms\" is not an array");
  for (const nlohmann::json& a : fa) {
    if (!a.is_array() || a.size() != 2 || !a[1].is_number())
      r.Fail("a false alarm is not [alarm, t_s]");
    c.false_alarms.push_back({r.Alarm(a[0]), a[1].get<double>()});
  }
  c.f_act_rises_fault_free = static_cast<int>(r.Integer("f_act_rises"));
  c.t_dt_s = r.TimeOrNull("t_dt_s");
  c.t_it_s = r.TimeOrNull("t_it_s");
  c.r_fd = r.Number("r_fd");
  c.r_fi = r.Number("r_fi");
  c.r_td = r.Number("r_td");
  c.r_ti = r.Number("r_ti");
  c.r_mi = r.Number("r_mi");
  c.actuator_closeness = r.Number("actuator_closeness");
  c.sensor_closeness = r.Number("sensor_closeness");
  c.noise_bound_s = r.TimeOrNull("noise_bound_s");
  c.identification_bound_s = r.TimeOrNull("identification_bound_s");
  return c;
}

CampaignResultsHeader ParseHeader(const LineReader& r) {
  if (r.String("schema") != kCampaignResultsSchema) {
    r.Fail("not a campaign results file (expected schema \"" + std::string(kCampaignResultsSchema) +
           "\")");
  }
  CampaignResultsHeader h;
  h.spec = r.String("spec");
  h.spec_fingerprint = r.String("spec_fingerprint");
  h.models_fingerprint = r.String("models_fingerprint");
  h.fdi_fingerprint = r.String("fdi_fingerprint");
  h.fdi_code = r.String("fdi_code");
  h.scenarios = r.Integer("scenarios");
  const std::string shard = r.String("shard");
  const std::size_t slash = shard.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    h.shard = std::stoi(shard.substr(0, slash));
    h.shards = std::stoi(shard.substr(slash + 1));
  } catch (const std::exception&) {
    r.Fail("\"shard\" is not K/N");
  }
  if (h.shards < 1 || h.shard < 0 || h.shard >= h.shards || h.scenarios < 0) {
    r.Fail("\"shard\" " + shard + " or \"scenarios\" out of range");
  }
  return h;
}

}  // namespace

std::string CampaignRecordLine(const CampaignRecord& c) {
  Json j;
  j["i"] = c.index;
  j["day"] = c.day;
  if (c.day) j["day_seed"] = c.day_seed;
  j["class"] = CampaignFaultName(c.fault);
  j["sensor"] = c.sensor >= 0 ? Json(c.sensor + 1) : Json(nullptr);
  j["onset_s"] = Time(c.onset_s);
  j["duration_s"] = c.duration_s;
  j["h3_cm"] = c.h3_cm;
  j["f_act_s"] = Time(c.f_act_s);
  j["identified_s"] = Time(c.identified_s);
  j["alarm"] = CampaignAlarmName(c.alarm);
  j["alarm_s"] = Time(c.alarm_s);
  j["reconfigured_s"] = Time(c.reconfigured_s);
  j["overflow"] = c.overflow;
  j["settle_s"] = Time(c.settle_s);
  j["iae_cm_s"] = c.iae_cm_s;
  j["fault_free_h"] = c.fault_free_h;
  Json fa = Json::array();
  for (const FalseAlarm& a : c.false_alarms)
    fa.push_back(Json::array({CampaignAlarmName(a.alarm), a.t_s}));
  j["false_alarms"] = fa;
  j["f_act_rises"] = c.f_act_rises_fault_free;
  j["t_dt_s"] = Time(c.t_dt_s);
  j["t_it_s"] = Time(c.t_it_s);
  j["r_fd"] = c.r_fd;
  j["r_fi"] = c.r_fi;
  j["r_td"] = c.r_td;
  j["r_ti"] = c.r_ti;
  j["r_mi"] = c.r_mi;
  j["actuator_closeness"] = c.actuator_closeness;
  j["sensor_closeness"] = c.sensor_closeness;
  j["noise_bound_s"] = Time(c.noise_bound_s);
  j["identification_bound_s"] = Time(c.identification_bound_s);
  return j.dump() + "\n";
}

std::string CampaignResultsText(const CampaignResults& results) {
  std::string s = HeaderJson(results.header).dump() + "\n";
  for (const CampaignRecord& r : results.records) s += CampaignRecordLine(r);
  return s;
}

CampaignResults ReadCampaignResults(const std::string& path) {
  const std::string text = ReadFile(path);
  CampaignResults out;
  std::size_t pos = 0;
  int line = 0;
  bool have_header = false;
  std::int64_t last = -1;
  while (pos < text.size()) {
    ++line;
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      throw Error(path + ":" + std::to_string(line),
                  "the last line has no end (a truncated file?)");
    }
    const std::string s = text.substr(pos, end - pos);
    pos = end + 1;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(s);
    } catch (const nlohmann::json::exception& e) {
      throw Error(path + ":" + std::to_string(line), std::string("not a JSON object: ") + e.what());
    }
    if (!j.is_object()) throw Error(path + ":" + std::to_string(line), "not a JSON object");
    const LineReader r(path, line, j);
    if (!have_header) {
      out.header = ParseHeader(r);
      have_header = true;
      continue;
    }
    CampaignRecord c = ParseRecord(r);
    const auto i = static_cast<std::int64_t>(c.index);
    if (i <= last)
      r.Fail("scenario " + std::to_string(i) + " after scenario " + std::to_string(last) +
             ": out of order");
    if (i >= out.header.scenarios || i % out.header.shards != out.header.shard) {
      r.Fail("scenario " + std::to_string(i) + " is not in shard " +
             std::to_string(out.header.shard) + "/" + std::to_string(out.header.shards) + " of " +
             std::to_string(out.header.scenarios));
    }
    last = i;
    out.records.push_back(std::move(c));
  }
  if (!have_header) throw Error(path, "empty: no header line");
  const std::int64_t expected =
      out.header.scenarios > out.header.shard
          ? (out.header.scenarios - out.header.shard + out.header.shards - 1) / out.header.shards
          : 0;
  if (static_cast<std::int64_t>(out.records.size()) != expected) {
    throw Error(path + ":" + std::to_string(line + 1),
                "shard " + std::to_string(out.header.shard) + "/" +
                    std::to_string(out.header.shards) + " has " + std::to_string(expected) +
                    " scenarios, the file " + std::to_string(out.records.size()) +
                    " (a truncated file?)");
  }
  return out;
}

CampaignResults MergeCampaignResults(const std::vector<std::string>& paths) {
  if (paths.empty()) throw Error("campaign merge", "no results files");
  std::vector<CampaignResults> parts;
  for (const std::string& p : paths) parts.push_back(ReadCampaignResults(p));
  const CampaignResultsHeader& h0 = parts.front().header;
  std::vector<bool> shard_seen(static_cast<std::size_t>(h0.shards), false);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const CampaignResultsHeader& h = parts[k].header;
    auto refuse = [&](const std::string& what) {
      throw Error(paths[k],
                  what + " than " + paths.front() + ": results of another campaign, not merged");
    };
    if (h.spec_fingerprint != h0.spec_fingerprint) refuse("another spec");
    if (h.models_fingerprint != h0.models_fingerprint) refuse("other observer models");
    if (h.fdi_fingerprint != h0.fdi_fingerprint) refuse("another FDI configuration");
    if (h.fdi_code != h0.fdi_code) refuse("other FDI code (" + h.fdi_code + ")");
    if (h.shards != h0.shards || h.scenarios != h0.scenarios) refuse("another sharding");
    if (shard_seen[static_cast<std::size_t>(h.shard)]) {
      throw Error(paths[k], "shard " + std::to_string(h.shard) + "/" + std::to_string(h.shards) +
                                " is given twice");
    }
    shard_seen[static_cast<std::size_t>(h.shard)] = true;
  }
  for (std::size_t s = 0; s < shard_seen.size(); ++s) {
    if (!shard_seen[s] && static_cast<std::int64_t>(s) < h0.scenarios) {
      throw Error("campaign merge",
                  "shard " + std::to_string(s) + "/" + std::to_string(h0.shards) + " is missing");
    }
  }
  CampaignResults out;
  out.header = h0;
  out.header.shard = 0;
  out.header.shards = 1;
  for (CampaignResults& p : parts) {
    for (CampaignRecord& r : p.records) out.records.push_back(std::move(r));
  }
  std::sort(out.records.begin(), out.records.end(),
            [](const CampaignRecord& a, const CampaignRecord& b) { return a.index < b.index; });
  return out;
}

std::string FileFingerprint(const std::string& path) { return Fingerprint(ReadFile(path)); }

std::string ModelsFingerprint(const std::string& models_dir) {
  std::string all;
  // The observers, then the one-step predictors present (FdiObserverSet): a new one changes it.
  const std::string predictors = std::string(kOneStepPredictorDir) + "/";
  for (const std::string& folder : {std::string(), predictors}) {
    for (const std::string& name : FdiObserverNames()) {
      const std::string path = models_dir + "/" + folder + name + ".json";
      if (!folder.empty() && !std::filesystem::exists(path)) continue;
      const std::string bytes = ReadFile(path);
      all += folder + name + ":" + std::to_string(bytes.size()) + ":" + bytes;
    }
  }
  return Fingerprint(all);
}

}  // namespace anfis::validation
