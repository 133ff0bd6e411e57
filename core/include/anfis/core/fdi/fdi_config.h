// The FDI configuration file (models/fdi.json, schema "anfis.fdi/1", docs/fdi.md): thresholds,
// persistence and hold-off counts, the observers of the multiple-model observers, the f_U mode,
// the 4-20 mA live-zero check, the controller gains and the reconfiguration switches of the
// runtime (runtime/fdi_system.h). Everything but the observers themselves, which live in their own
// model files (models/observers/x12.json ...).
//
// Loading validates every field and names the JSON pointer of a problem ("models/fdi.json:
// /mmo/thresholds_cm/1/b: must be > 0, found 0"); unknown keys are errors. Units: levels and
// thresholds of error functions in cm, decision functions in cm^2 (eq. (18), products of two
// errors) and cm^6 (eq. (19)), counts in samples, currents in mA, gains in %/cm and %/(cm.s).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/runtime/fdi_system.h"

namespace anfis {

inline constexpr char kFdiConfigSchema[] = "anfis.fdi/1";
// Largest MMO rewind window a configuration may ask for (samples): the host runtime's MaxRewind.
inline constexpr long long kFdiMaxRewindSamples = runtime::kFdiMaxRewindSamples;

// The observer names of the six slots, in the runtime's slot order: x12, x13, x21, x23, x31, x32.
const std::array<std::string, 6>& FdiObserverNames();
// The slot of an observer name, or -1.
int FdiObserverSlot(const std::string& name);

struct FdiConfig {
  std::string source;  // the file it came from, for messages
  std::string description;
  double sample_time_s = 1.0;
  // Plausible band of every estimate, cm: observers clamp to it (runtime ObserverTable).
  double band_min_cm = -10.0;
  double band_max_cm = 70.0;
  runtime::FdiParameters<double> params{};
  // Slots whose one-step predictions come from a one-step predictor (<models>/one-step/x12.json
  // ...: FdiObserverSet) instead of the observer: "one_step_predictors": ["x12", "x13"], ascending
  // slot order, each once; only with a one-step form. Empty: the observers' own (not written).
  std::vector<int> one_step_predictors;
  // How the thresholds were derived (calibration command, runs, margins): free-form, kept.
  nlohmann::json calibration = nlohmann::json::object();
};

// Parses and validates; `source` names the text in errors.
FdiConfig ParseFdiConfig(const std::string& text, const std::string& source);
FdiConfig LoadFdiConfig(const std::string& path);

// The file form (deterministic: DumpJson of it is byte-identical for identical configs).
nlohmann::ordered_json FdiConfigJson(const FdiConfig& config);
// Writes atomically (temporary file + rename).
void SaveFdiConfig(const FdiConfig& config, const std::string& path);

}  // namespace anfis
