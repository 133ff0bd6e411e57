// The JSON sidecar of a rig log: what the CSV cannot say about itself.
//
// A log "x.csv" is described by "x.json" (SidecarPath): schema "anfis.log/1", where the data
// came from ("simulator" or "rig"), a free description, the sample time in s, the unit of every
// column it lists, the seed of a simulated log, the version of the tool that wrote it, and two
// opaque JSON objects: the plant parameters of a simulated log (plant/plant_parameters.h fills
// them) and the options of the generator that made it (plant/excitation.h). Writing is atomic
// and deterministic (DumpJson: fixed key order, shortest round-trip doubles). Reading validates
// every field and rejects unknown ones; errors name the file and the JSON path
// ("data/train_1.json: /units/h1_cm"). ReadLogWithSidecar also checks that the pair agrees.
// Units are free strings, except that the rig columns must carry the units the toolchain
// computes in: t_s "s", u1_pct/u2_pct "%", h1_cm/h2_cm/h3_cm "cm".
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "anfis/core/log/log.h"

namespace anfis {

class JsonCursor;

inline constexpr const char* kLogSidecarSchema = "anfis.log/1";

struct LogSidecar {
  std::string source = "simulator";          // "simulator" or "rig"
  std::string description;                   // free text for people
  double sample_time_s = 1.0;                // must equal the CSV's time step
  std::map<std::string, std::string> units;  // column name -> unit ("cm", "%", "s", ...)
  std::optional<std::uint64_t> seed;         // seed of a simulated log
  std::string tool_version;                  // anfis::Version() of the writer
  // Opaque JSON objects; null when absent. Written in the order their keys were inserted.
  nlohmann::ordered_json plant_parameters;  // e.g. plant::PlantParametersToJson()
  nlohmann::ordered_json generator;         // e.g. the excitation generator's options

  // Field-level validity (source, sample time, units, opaque members are objects or null).
  bool IsValid(std::string* error) const;
};

// A sidecar for `log` written by this tool now: tool_version = Version(), sample_time_s from
// the log, and the unit of every column whose name ends in a known unit suffix (UnitOfColumn).
LogSidecar MakeLogSidecar(const Log& log, const std::string& source,
                          const std::string& description);

// The unit a column name implies by its suffix: "_s" -> "s", "_pct" -> "%", "_cm" -> "cm",
// "_cm3_s" -> "cm^3/s", "_ma" -> "mA"; "" when the name has none of them.
std::string UnitOfColumn(const std::string& name);

// Serialises (DumpJson); throws Error when !sidecar.IsValid().
std::string FormatLogSidecar(const LogSidecar& sidecar);
void WriteLogSidecar(const std::string& path, const LogSidecar& sidecar);  // atomic

// Validates and reads a parsed sidecar document.
LogSidecar ParseLogSidecar(const JsonCursor& json);
LogSidecar ReadLogSidecar(const std::string& path);

// Throws Error (where = "<sidecar_path>: <JSON path>") unless the sidecar agrees with the log:
// sample_time_s equals the log's first time step within `time_step_tolerance` of a step, every
// column listed in units exists in the log, and every rig column present in the log has a unit.
void CheckSidecarAgreesWithLog(const LogSidecar& sidecar, const std::string& sidecar_path,
                               const Log& log, double time_step_tolerance = 1e-6);

struct LogWithSidecar {
  Log log;
  LogSidecar sidecar;
};

// Reads csv_path strictly (ReadLogCsv), its sidecar SidecarPath(csv_path), and checks that
// they agree.
LogWithSidecar ReadLogWithSidecar(const std::string& csv_path, const LogReadOptions& options = {});

// Checks agreement first, then writes the CSV and the sidecar (each atomically).
void WriteLogWithSidecar(const std::string& csv_path, const Log& log, const LogSidecar& sidecar,
                         const LogWriteOptions& options = {});

}  // namespace anfis
