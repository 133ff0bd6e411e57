#include "anfis/core/fdi/fdi_observers.h"

#include <cmath>
#include <filesystem>
#include <utility>

#include "anfis/core/model/model_json.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis {

namespace {

using runtime::ObserverSignal;

struct SignalName {
  ObserverSignal signal;
  const char* name;
};
constexpr SignalName kSignalNames[] = {
    {ObserverSignal::kH1, "h1_cm"},  {ObserverSignal::kH2, "h2_cm"},
    {ObserverSignal::kH3, "h3_cm"},  {ObserverSignal::kU1, "u1_pct"},
    {ObserverSignal::kU2, "u2_pct"}, {ObserverSignal::kSelf, kSelfSignal},
};

const char* kLevelNames[3] = {"h1_cm", "h2_cm", "h3_cm"};

template <typename Capacity>
void CheckFits(const AnfisModel& m, const std::string& where) {
  const auto fail = [&](const std::string& what) { throw Error(where, what); };
  if (m.num_inputs() > Capacity::kMaxInputs) {
    fail(std::to_string(m.num_inputs()) + " inputs, the FDI runtime holds at most " +
         std::to_string(Capacity::kMaxInputs));
  }
  if (m.num_rules() > Capacity::kMaxRules) {
    fail(std::to_string(m.num_rules()) + " rules, the FDI runtime holds at most " +
         std::to_string(Capacity::kMaxRules));
  }
  if (m.num_mfs() > Capacity::kMaxMfs) {
    fail(std::to_string(m.num_mfs()) + " MFs, the FDI runtime holds at most " +
         std::to_string(Capacity::kMaxMfs));
  }
}

}  // namespace

bool ObserverSignalOf(const std::string& signal, ObserverSignal* out) {
  for (const SignalName& s : kSignalNames) {
    if (signal == s.name) {
      *out = s.signal;
      return true;
    }
  }
  return false;
}

const char* ObserverSignalName(ObserverSignal signal) {
  for (const SignalName& s : kSignalNames) {
    if (s.signal == signal) return s.name;
  }
  return "?";
}

FdiObserverSet FdiObserverSet::Load(const std::string& models_dir, double sample_time_s,
                                    double band_min_cm, double band_max_cm) {
  std::array<AnfisModel, 6> models;
  std::array<std::string, 6> sources;
  for (size_t s = 0; s < 6; ++s) {
    sources[s] = models_dir + "/" + FdiObserverNames()[s] + ".json";
    models[s] = LoadModel(sources[s]);
  }
  FdiObserverSet set =
      FromModels(std::move(models), sources, sample_time_s, band_min_cm, band_max_cm);
  set.predictor_dir_ = models_dir + "/" + kOneStepPredictorDir;
  for (size_t s = 0; s < 6; ++s) {
    const std::string path = set.predictor_dir_ + "/" + FdiObserverNames()[s] + ".json";
    if (std::filesystem::exists(path)) {
      set.AddPredictor(s, LoadModel(path), path, sample_time_s, band_min_cm, band_max_cm);
    }
  }
  return set;
}

FdiObserverSet FdiObserverSet::FromModels(std::array<AnfisModel, 6> models,
                                          const std::array<std::string, 6>& sources,
                                          double sample_time_s, double band_min_cm,
                                          double band_max_cm) {
  FdiObserverSet set;
  for (size_t s = 0; s < 6; ++s) {
    set.Add(s, s, std::move(models[s]), sources[s], sample_time_s, band_min_cm, band_max_cm);
  }
  return set;
}

void FdiObserverSet::AddPredictor(size_t slot, AnfisModel model, const std::string& source,
                                  double sample_time_s, double band_min_cm, double band_max_cm) {
  if (slot >= 6) throw Error(source, "no observer slot " + std::to_string(slot));
  Add(6 + slot, slot, std::move(model), source, sample_time_s, band_min_cm, band_max_cm);
}

void FdiObserverSet::Add(size_t entry, size_t s, AnfisModel model, const std::string& src,
                         double sample_time_s, double band_min_cm, double band_max_cm) {
  const AnfisModel& m = model;
  m.Validate();
  if (m.kind() != ModelKind::kObserver) throw Error(src + ": /kind", "must be \"observer\"");
  const int state = runtime::ObserverSlotState(s);
  const int sensor = runtime::ObserverSlotSensor(s);
  if (m.output() != kLevelNames[state]) {
    throw Error(src + ": /output", "observer " + FdiObserverNames()[s] + " must estimate " +
                                       kLevelNames[state] + ", found \"" + m.output() + "\"");
  }
  if (std::fabs(m.sample_time_s() - sample_time_s) > 1e-9 * sample_time_s) {
    throw Error(src + ": /sample_time_s", "is " + FormatFixedPrintf(m.sample_time_s(), 6) +
                                              " s, the FDI runs at " +
                                              FormatFixedPrintf(sample_time_s, 6) + " s");
  }
  CheckFits<HostFdiCapacity>(m, src);
  auto regs = std::make_unique<std::vector<runtime::ObserverRegressorRef>>();
  int sensor_read = -1;  // the level the model reads, 0-based
  for (size_t i = 0; i < m.num_inputs(); ++i) {
    const ModelInput& in = m.inputs()[i];
    const std::string where = src + ": /inputs/" + std::to_string(i);
    ObserverSignal signal;
    if (!ObserverSignalOf(in.signal, &signal)) {
      throw Error(where + "/signal", "\"" + in.signal +
                                         "\" is not a signal of the FDI runtime (h1_cm, h2_cm, "
                                         "h3_cm, u1_pct, u2_pct, self)");
    }
    const bool level = signal == ObserverSignal::kH1 || signal == ObserverSignal::kH2 ||
                       signal == ObserverSignal::kH3;
    if (level && static_cast<int>(signal) != sensor) {
      throw Error(where + "/signal", "observer " + FdiObserverNames()[s] + " may read " +
                                         kLevelNames[sensor] + " only, found " + in.signal);
    }
    if ((signal == ObserverSignal::kU1 || signal == ObserverSignal::kU2) && in.lag < 1) {
      throw Error(where + "/lag", in.signal +
                                      " with lag 0 is not causal in closed loop: the command "
                                      "of sample k is computed from the estimate of sample k");
    }
    if (static_cast<size_t>(in.lag) > HostFdiCapacity::kMaxLag) {
      throw Error(where + "/lag", "lag " + std::to_string(in.lag) + " exceeds the FDI runtime's " +
                                      std::to_string(HostFdiCapacity::kMaxLag));
    }
    if (level) sensor_read = static_cast<int>(signal);
    regs->push_back({signal, static_cast<std::uint32_t>(in.lag)});
  }
  if (sensor_read < 0) {
    throw Error(src + ": /inputs", "observer " + FdiObserverNames()[s] +
                                       " reads no level: it "
                                       "must read " +
                                       kLevelNames[sensor] + " (its sensor)");
  }
  // The fast path's constants (runtime/sugeno_fast.h), or none: a bell MF, or a width or
  // scale without a normal reciprocal, keeps the observer on SugenoEvaluate.
  const runtime::SugenoView<double> view = model.View();
  auto inverses =
      std::make_unique<std::vector<double>>(view.num_inputs + runtime::SugenoNumMfs(view));
  runtime::SugenoReciprocals<double> reciprocals{nullptr, nullptr};
  if (runtime::ComputeSugenoReciprocals(view, inverses->data(),
                                        inverses->data() + view.num_inputs)) {
    reciprocals = {inverses->data(), inverses->data() + view.num_inputs};
  } else {
    inverses->clear();
  }
  models_[entry] = std::make_unique<AnfisModel>(std::move(model));
  sources_[entry] = src;
  regressors_[entry] = std::move(regs);
  reciprocals_[entry] = std::move(inverses);
  // state and sensor 1-based (x_ij), from /output and the level read.
  tables_[entry] = std::make_unique<runtime::ObserverTable<double>>(
      runtime::ObserverTable<double>{models_[entry]->View(), regressors_[entry]->data(),
                                     band_min_cm, band_max_cm, static_cast<std::uint8_t>(state + 1),
                                     static_cast<std::uint8_t>(sensor_read + 1), reciprocals});
  if (!runtime::ObserverTableFits<double, HostFdiCapacity>(*tables_[entry])) {
    throw Error(src, "the model does not fit the FDI runtime's observer table");
  }
}

void FdiObserverSet::RequirePredictors(const FdiConfig& config) const {
  bool predicted[6] = {};
  for (size_t k = 0; k < config.one_step_predictors.size(); ++k) {
    const auto s = static_cast<size_t>(config.one_step_predictors[k]);
    predicted[s] = true;
    if (has_predictor(s)) continue;
    throw Error(config.source + ": /one_step_predictors/" + std::to_string(k),
                FdiObserverNames()[s] + " has no one-step predictor" +
                    (predictor_dir_.empty() ? std::string()
                                            : " (" + predictor_dir_ + "/" + FdiObserverNames()[s] +
                                                  ".json not found)"));
  }
  // The change time's slack needs every MMO's one-step model to read u1 at lag 1 only
  // (runtime/one_step_mmo.h; FdiSystem::Init refuses it too).
  if (config.params.one_step_mmo.change_slack_samples == 0) return;
  for (const std::uint8_t slot : config.params.mmo_observer) {
    const std::size_t lag = runtime::ObserverU1MaxLag(*tables_[predicted[slot] ? 6 + slot : slot]);
    if (lag > 1) {
      throw Error(config.source + ": /mmo/one_step/change_slack_samples",
                  "the MMO model of " + FdiObserverNames()[slot] + " reads u1 at lag " +
                      std::to_string(lag) +
                      "; a slack of the change time needs u1 at lag 1 only (or set it to 0)");
    }
  }
}

runtime::FdiTables<double> FdiObserverSet::Tables(const FdiConfig& config) const {
  RequirePredictors(config);
  runtime::FdiTables<double> t{};
  for (size_t s = 0; s < 6; ++s) t.observers[s] = tables_[s].get();
  for (const int slot : config.one_step_predictors) {
    t.predictors[slot] = tables_[6 + static_cast<size_t>(slot)].get();
  }
  t.params = config.params;
  return t;
}

}  // namespace anfis
