#include "anfis/core/log/log_sidecar.h"

#include <cmath>
#include <utility>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/version.h"

namespace anfis {

namespace {

// The units the toolchain computes in; a rig log in other units would be silently misread.
const std::map<std::string, std::string>& RigColumnUnits() {
  static const std::map<std::string, std::string> units = {{"t_s", "s"},    {"u1_pct", "%"},
                                                           {"u2_pct", "%"}, {"h1_cm", "cm"},
                                                           {"h2_cm", "cm"}, {"h3_cm", "cm"}};
  return units;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// True when every number inside `j` is finite (DumpJson would write NaN/Inf as null).
bool AllFinite(const nlohmann::ordered_json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured()) {
    for (const auto& element : j) {
      if (!AllFinite(element)) return false;
    }
  }
  return true;
}

// Why a unit map entry is wrong, or "".
std::string UnitProblem(const std::string& column, const std::string& unit) {
  if (column.empty()) return "empty column name";
  if (unit.empty()) return "empty unit (use \"1\" for a dimensionless column)";
  const auto& rig = RigColumnUnits();
  const auto it = rig.find(column);
  if (it != rig.end() && unit != it->second) {
    return "the unit of " + column + " must be \"" + it->second + "\", found \"" + unit + "\"";
  }
  return "";
}

// Why an opaque member is wrong, or "".
std::string OpaqueProblem(const nlohmann::ordered_json& j) {
  if (j.is_null()) return "";
  if (!j.is_object()) return std::string("must be a JSON object, found ") + j.type_name();
  if (!AllFinite(j)) return "contains a number that is not finite";
  return "";
}

// A member kept as opaque JSON: it must be an object, its content is the owner's business.
nlohmann::ordered_json OpaqueObject(const JsonCursor& member) {
  member.RequireObject();
  return nlohmann::ordered_json(member.raw());
}

}  // namespace

bool LogSidecar::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (source != "simulator" && source != "rig") {
    return fail("source must be \"simulator\" or \"rig\", found \"" + source + "\"");
  }
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0)) {
    return fail("sample_time_s must be finite and > 0");
  }
  for (const auto& [column, unit] : units) {
    const std::string problem = UnitProblem(column, unit);
    if (!problem.empty()) return fail("units: " + problem);
  }
  if (tool_version.empty()) return fail("tool_version is empty");
  std::string problem = OpaqueProblem(plant_parameters);
  if (!problem.empty()) return fail("plant_parameters " + problem);
  problem = OpaqueProblem(generator);
  if (!problem.empty()) return fail("generator " + problem);
  return true;
}

std::string UnitOfColumn(const std::string& name) {
  // Longest suffix first: "_cm3_s" also ends in "_s".
  static const std::pair<const char*, const char*> suffixes[] = {
      {"_cm3_s", "cm^3/s"}, {"_pct", "%"}, {"_cm", "cm"}, {"_ma", "mA"}, {"_s", "s"}};
  for (const auto& [suffix, unit] : suffixes) {
    if (EndsWith(name, suffix)) return unit;
  }
  return name == "t_s" ? "s" : "";
}

LogSidecar MakeLogSidecar(const Log& log, const std::string& source,
                          const std::string& description) {
  LogSidecar s;
  s.source = source;
  s.description = description;
  s.sample_time_s = log.SampleTime();
  s.tool_version = Version();
  for (const std::string& column : log.columns) {
    const std::string unit = UnitOfColumn(column);
    if (!unit.empty()) s.units[column] = unit;
  }
  return s;
}

std::string FormatLogSidecar(const LogSidecar& sidecar) {
  std::string error;
  if (!sidecar.IsValid(&error)) throw Error("log sidecar", error);
  nlohmann::ordered_json j;
  j["schema"] = kLogSidecarSchema;
  j["source"] = sidecar.source;
  j["description"] = sidecar.description;
  j["sample_time_s"] = sidecar.sample_time_s;
  j["units"] = nlohmann::ordered_json::object();
  for (const auto& [column, unit] : sidecar.units) j["units"][column] = unit;
  if (sidecar.seed) j["seed"] = *sidecar.seed;
  j["tool_version"] = sidecar.tool_version;
  if (!sidecar.plant_parameters.is_null()) j["plant_parameters"] = sidecar.plant_parameters;
  if (!sidecar.generator.is_null()) j["generator"] = sidecar.generator;
  return DumpJson(j);
}

void WriteLogSidecar(const std::string& path, const LogSidecar& sidecar) {
  WriteFileAtomically(path, FormatLogSidecar(sidecar));
}

LogSidecar ParseLogSidecar(const JsonCursor& j) {
  j.RejectUnknownKeys({"schema", "source", "description", "sample_time_s", "units", "seed",
                       "tool_version", "plant_parameters", "generator"});
  if (j["schema"].String() != kLogSidecarSchema) {
    j["schema"].Fail(std::string("unsupported schema (expected \"") + kLogSidecarSchema + "\")");
  }
  LogSidecar s;
  s.source = j["source"].Choice({"simulator", "rig"});
  s.description = j.StringOr("description", "");
  s.sample_time_s = j["sample_time_s"].PositiveNumber();
  const JsonCursor units = j["units"];
  units.RequireObject();
  for (const auto& item : units.raw().items()) {
    const JsonCursor unit = units[item.key()];
    const std::string text = unit.String();
    const std::string problem = UnitProblem(item.key(), text);
    if (!problem.empty()) unit.Fail(problem);
    s.units[item.key()] = text;
  }
  if (j.Has("seed")) {
    const JsonCursor seed = j["seed"];
    // Parsed JSON keeps non-negative integers as unsigned 64-bit, so every seed round-trips.
    if (!seed.raw().is_number_unsigned()) {
      seed.Fail(
          std::string("expected a non-negative integer, found ") +
          (seed.raw().is_number() ? "a negative or fractional number" : seed.raw().type_name()));
    }
    s.seed = seed.raw().get<std::uint64_t>();
  }
  s.tool_version = j["tool_version"].String();
  if (s.tool_version.empty()) j["tool_version"].Fail("empty tool version");
  if (j.Has("plant_parameters")) s.plant_parameters = OpaqueObject(j["plant_parameters"]);
  if (j.Has("generator")) s.generator = OpaqueObject(j["generator"]);
  return s;
}

LogSidecar ReadLogSidecar(const std::string& path) {
  return ParseLogSidecar(JsonCursor::ParseFile(path));
}

void CheckSidecarAgreesWithLog(const LogSidecar& sidecar, const std::string& sidecar_path,
                               const Log& log, double time_step_tolerance) {
  auto fail = [&](const std::string& json_path, const std::string& what) {
    throw Error(sidecar_path + ": " + json_path, what);
  };
  if (log.rows() >= 2) {
    const double dt = log.SampleTime();
    if (!(std::fabs(sidecar.sample_time_s - dt) <= time_step_tolerance * dt)) {
      fail("/sample_time_s", "sample time " + FormatMaxDigits(sidecar.sample_time_s) +
                                 " s disagrees with the log's time step " + FormatMaxDigits(dt) +
                                 " s");
    }
  }
  for (const auto& item : sidecar.units) {
    if (log.IndexOf(item.first) < 0) {
      fail("/units/" + JsonPointerToken(item.first),
           "the log has no column \"" + item.first + "\"");
    }
  }
  for (const auto& item : RigColumnUnits()) {
    if (log.IndexOf(item.first) >= 0 && sidecar.units.count(item.first) == 0) {
      fail("/units", "no unit for the log's column \"" + item.first + "\" (expected \"" +
                         item.second + "\")");
    }
  }
}

LogWithSidecar ReadLogWithSidecar(const std::string& csv_path, const LogReadOptions& options) {
  LogWithSidecar out;
  out.log = ReadLogCsv(csv_path, options);
  const std::string sidecar_path = SidecarPath(csv_path);
  out.sidecar = ReadLogSidecar(sidecar_path);
  CheckSidecarAgreesWithLog(out.sidecar, sidecar_path, out.log, options.time_step_tolerance);
  return out;
}

void WriteLogWithSidecar(const std::string& csv_path, const Log& log, const LogSidecar& sidecar,
                         const LogWriteOptions& options) {
  const std::string sidecar_path = SidecarPath(csv_path);
  CheckSidecarAgreesWithLog(sidecar, sidecar_path, log);
  // Format both before writing either, so that a formatting error leaves no half pair behind.
  const std::string csv = FormatLogCsv(log, options);
  const std::string json = FormatLogSidecar(sidecar);
  WriteFileAtomically(csv_path, csv);
  WriteFileAtomically(sidecar_path, json);
}

}  // namespace anfis
