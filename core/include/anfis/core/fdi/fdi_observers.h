// The six dedicated observers as the runtime sees them: AnfisModels read from a models folder
// (x12.json ... x32.json), their regressors mapped to runtime signals, and the runtime tables
// (runtime/dedicated_observer.h) pointing into the models' storage. This is the reference
// interpreter of the FDI on the host: runtime::FdiSystem<double> over these tables runs the very
// logic the generated firmware runs, fed by the JSON models instead of constexpr tables.
//
// Checks (anfis::Error naming the model file and JSON pointer): an observer is missing, is not an
// observer model, estimates the wrong level, reads no level or a level other than its slot's
// sensor, reads u1 or u2 with lag 0 (not causal in closed loop), has a sample time other than the
// FDI's, or does not fit HostFdiCapacity.
//
// Each table says which x_ij it is (ObserverTable::state from /output, ::sensor from the level the
// model reads, both 1-based) and carries the reciprocals of the fast path (runtime/sugeno_fast.h:
// 1.0 / scale per input, 1.0 / sigma per MF, computed by runtime::ComputeSugenoReciprocals) when
// every MF is Gaussian; the emitter prints these very doubles, so generated double code and this
// interpreter evaluate bit for bit the same.
//
// One-step predictors (FdiConfig::one_step_predictors, docs/fdi.md): a slot may also have a model
// trained for one-step accuracy, read from <models>/one-step/<name>.json when that file exists and
// checked as an observer of the same slot; the one-step forms of the FDI predict from it instead of
// the observer. Entries 0-5 below are the observers, 6 + s the predictor of slot s.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/runtime/dedicated_observer.h"
#include "anfis/runtime/fdi_system.h"

namespace anfis {

// Storage bounds of the host interpreter: far above what the trainer's defaults produce.
using HostFdiCapacity = runtime::ObserverCapacity<16, 16 * 128, 128, 32>;
using HostFdiSystem =
    runtime::FdiSystem<double, HostFdiCapacity, static_cast<std::size_t>(kFdiMaxRewindSamples)>;

// The runtime signal of a log column name ("h1_cm" ... "u2_pct", "self"), or false.
bool ObserverSignalOf(const std::string& signal, runtime::ObserverSignal* out);
// Its name ("h1_cm", ..., "self").
const char* ObserverSignalName(runtime::ObserverSignal signal);

// The folder of the one-step predictors inside a models folder.
inline constexpr char kOneStepPredictorDir[] = "one-step";

class FdiObserverSet {
 public:
  // Loads <dir>/x12.json ... <dir>/x32.json and every <dir>/one-step/x12.json ... present, and
  // checks them (see the top).
  static FdiObserverSet Load(const std::string& models_dir, double sample_time_s,
                             double band_min_cm, double band_max_cm);
  // From models already in memory (slot order); `sources` name them in errors.
  static FdiObserverSet FromModels(std::array<AnfisModel, 6> models,
                                   const std::array<std::string, 6>& sources, double sample_time_s,
                                   double band_min_cm, double band_max_cm);

  // Adds (or replaces) the one-step predictor of `slot`, checked as its observer is.
  void AddPredictor(std::size_t slot, AnfisModel model, const std::string& source,
                    double sample_time_s, double band_min_cm, double band_max_cm);

  FdiObserverSet(FdiObserverSet&&) = default;
  FdiObserverSet& operator=(FdiObserverSet&&) = default;

  static constexpr std::size_t kEntries = 12;  // 6 observers, then 6 optional predictors
  // Whether an entry holds a model (observers always; a predictor only when loaded or added).
  bool has(std::size_t entry) const { return models_.at(entry) != nullptr; }
  bool has_predictor(std::size_t slot) const { return has(6 + slot); }
  // Entry `slot` < 12 (see the top); a predictor entry must be has().
  const AnfisModel& model(std::size_t slot) const { return *models_.at(slot); }
  const std::string& source(std::size_t slot) const { return sources_.at(slot); }
  const runtime::ObserverTable<double>& table(std::size_t slot) const { return *tables_.at(slot); }
  const std::vector<runtime::ObserverRegressorRef>& regressors(std::size_t slot) const {
    return *regressors_.at(slot);
  }
  // The FDI tables over these observers, the predictors the configuration names (an Error at
  // /one_step_predictors/k when one is missing) and the configuration's parameters.
  runtime::FdiTables<double> Tables(const FdiConfig& config) const;
  // That Error, when the configuration names a predictor this set lacks; and one at
  // /mmo/one_step/change_slack_samples when a slack is set and an MMO's model reads u1 at a lag
  // above 1.
  void RequirePredictors(const FdiConfig& config) const;

 private:
  FdiObserverSet() = default;
  void Add(std::size_t entry, std::size_t slot, AnfisModel model, const std::string& source,
           double sample_time_s, double band_min_cm, double band_max_cm);
  // Heap-held so that the tables' pointers survive moves of the set.
  std::array<std::unique_ptr<AnfisModel>, kEntries> models_;
  std::array<std::string, kEntries> sources_;
  std::array<std::unique_ptr<std::vector<runtime::ObserverRegressorRef>>, kEntries> regressors_;
  // [num_inputs] 1 / scale, then [num_mfs] 1 / sigma; empty when the table has none.
  std::array<std::unique_ptr<std::vector<double>>, kEntries> reciprocals_;
  std::array<std::unique_ptr<runtime::ObserverTable<double>>, kEntries> tables_;
  std::string predictor_dir_;  // where Load looked for predictors ("": FromModels)
};

}  // namespace anfis
