// The compiled generated tables (cmake/AnfisGenerated.cmake builds of the default models): bit for
// bit the JSON models and the FDI configuration (double) or their nearest floats, the same
// forward pass as the interpreter's AnfisModel::View() on 10^5 random inputs per observer, a
// capacity that fits, and the static footprint the emitter reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "anfis/codegen/emitter.h"
#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "fdi_tables.h"
#include "float_fdi_tables.h"

namespace anfis {
namespace {

using runtime::ObserverTable;
using runtime::SugenoView;

struct Fixture {
  Fixture()
      : config(LoadFdiConfig("models/fdi.json")),
        set(FdiObserverSet::Load("models/observers", config.sample_time_s, config.band_min_cm,
                                 config.band_max_cm)) {}
  FdiConfig config;
  FdiObserverSet set;
};

const Fixture& Default() {
  static const Fixture* f = new Fixture;
  return *f;
}

std::size_t NumMfs(const SugenoView<double>& v) { return runtime::SugenoNumMfs(v); }

template <typename T>
void ExpectEqualBits(const T* a, const T* b, std::size_t n, const char* what, std::size_t slot) {
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(std::memcmp(&a[k], &b[k], sizeof(T)), 0)
        << FdiObserverNames()[slot] << " " << what << "[" << k << "]: " << a[k] << " vs " << b[k];
  }
}

// `generated` holds exactly static_cast<T>() of every number of the interpreter's table.
template <typename T>
void ExpectTableIs(const ObserverTable<T>& generated, const ObserverTable<double>& host,
                   std::size_t slot) {
  const SugenoView<T>& g = generated.model;
  const SugenoView<double>& h = host.model;
  ASSERT_EQ(g.partition, h.partition);
  ASSERT_EQ(g.num_inputs, h.num_inputs);
  ASSERT_EQ(g.num_rules, h.num_rules);
  const std::size_t n = h.num_inputs, mfs = NumMfs(h);
  const std::size_t params = mfs * runtime::kMembershipParamStride;
  const std::size_t cons = h.num_rules * runtime::SugenoConsequentStride(n);
  const auto cast = [](const double* v, std::size_t count) {
    std::vector<T> out(count);
    for (std::size_t k = 0; k < count; ++k) out[k] = static_cast<T>(v[k]);
    return out;
  };
  ExpectEqualBits(g.mf_params, cast(h.mf_params, params).data(), params, "mf_params", slot);
  ExpectEqualBits(g.input_offsets, cast(h.input_offsets, n).data(), n, "offsets", slot);
  ExpectEqualBits(g.input_scales, cast(h.input_scales, n).data(), n, "scales", slot);
  ExpectEqualBits(g.consequents, cast(h.consequents, cons).data(), cons, "consequents", slot);
  for (std::size_t k = 0; k < mfs; ++k) EXPECT_EQ(g.mf_kinds[k], h.mf_kinds[k]);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(generated.regressors[i].signal, host.regressors[i].signal);
    EXPECT_EQ(generated.regressors[i].lag, host.regressors[i].lag);
  }
  EXPECT_EQ(generated.band_min, static_cast<T>(host.band_min));
  EXPECT_EQ(generated.band_max, static_cast<T>(host.band_max));
  // Which x_ij (1-based), and the fast path's reciprocals: the interpreter's doubles (or their
  // nearest floats), so that generated double code and the interpreter evaluate bit for bit alike.
  EXPECT_EQ(generated.state, runtime::ObserverSlotState(slot) + 1);
  EXPECT_EQ(generated.sensor, runtime::ObserverSlotSensor(slot) + 1);
  EXPECT_EQ(generated.state, host.state);
  EXPECT_EQ(generated.sensor, host.sensor);
  ASSERT_NE(host.reciprocals.inv_scales, nullptr);
  ASSERT_NE(generated.reciprocals.inv_scales, nullptr);
  ASSERT_NE(generated.reciprocals.inv_widths, nullptr);
  ExpectEqualBits(generated.reciprocals.inv_scales, cast(host.reciprocals.inv_scales, n).data(), n,
                  "inv_scales", slot);
  ExpectEqualBits(generated.reciprocals.inv_widths, cast(host.reciprocals.inv_widths, mfs).data(),
                  mfs, "inv_widths", slot);
}

TEST(GeneratedTables, DoubleTablesAreTheJsonModelsBitForBit) {
  for (std::size_t s = 0; s < 6; ++s) {
    ExpectTableIs(*anfis_fdi::kFdiTables.observers[s], Default().set.table(s), s);
  }
  EXPECT_EQ(anfis_fdi::kFdiTables.observers[runtime::kX23], &anfis_fdi::kX23);
}

TEST(GeneratedTables, FloatTablesAreTheNearestFloatsOfTheModels) {
  for (std::size_t s = 0; s < 6; ++s) {
    ExpectTableIs(*anfis_fdi_float::kFdiTables.observers[s], Default().set.table(s), s);
  }
}

// Every field of runtime::FdiParameters, generated against models/fdi.json as loaded.
template <typename T>
void ExpectParametersAre(const runtime::FdiParameters<T>& g,
                         const runtime::FdiParameters<double>& h) {
  const auto t = [](double v) { return static_cast<T>(v); };
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(g.sensor_alarms.threshold[i][m], t(h.sensor_alarms.threshold[i][m]));
    }
  }
  EXPECT_EQ(g.sensor_alarms.persistence, h.sensor_alarms.persistence);
  EXPECT_EQ(g.sensor_alarms.hold_off, h.sensor_alarms.hold_off);
  EXPECT_EQ(g.actuator.eta_a_threshold, t(h.actuator.eta_a_threshold));
  EXPECT_EQ(g.actuator.persistence, h.actuator.persistence);
  EXPECT_EQ(g.actuator.hold_off, h.actuator.hold_off);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(g.mmo_observer[i], h.mmo_observer[i]);
    EXPECT_EQ(g.mmo_thresholds[i].gamma_a, t(h.mmo_thresholds[i].gamma_a));
    EXPECT_EQ(g.mmo_thresholds[i].gamma_b, t(h.mmo_thresholds[i].gamma_b));
    EXPECT_EQ(g.mmo_thresholds[i].gamma_c, t(h.mmo_thresholds[i].gamma_c));
    EXPECT_EQ(g.mmo_thresholds[i].gamma_u, t(h.mmo_thresholds[i].gamma_u));
  }
  EXPECT_EQ(g.mmo_offset_correction, h.mmo_offset_correction);
  EXPECT_EQ(g.rearm_samples, h.rearm_samples);
  EXPECT_EQ(g.detection, h.detection);
  EXPECT_EQ(g.onset_fraction, t(h.onset_fraction));
  EXPECT_EQ(g.fu_mode, h.fu_mode);
  EXPECT_EQ(g.exclusive, h.exclusive);
  EXPECT_EQ(g.live_zero_enabled, h.live_zero_enabled);
  EXPECT_EQ(g.live_zero.live_zero_ma, t(h.live_zero.live_zero_ma));
  EXPECT_EQ(g.live_zero.persistence, h.live_zero.persistence);
  EXPECT_EQ(g.confirmation.persistence, h.confirmation.persistence);
  EXPECT_EQ(g.confirmation.hold_off, h.confirmation.hold_off);
  EXPECT_EQ(g.mmo_rewind_samples, h.mmo_rewind_samples);
  const runtime::StateFeedbackConfig<T>* gc[2] = {&g.u1_control, &g.u2_control};
  const runtime::StateFeedbackConfig<double>* hc[2] = {&h.u1_control, &h.u2_control};
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < 3; ++i) EXPECT_EQ(gc[c]->gains.k[i], t(hc[c]->gains.k[i]));
    EXPECT_EQ(gc[c]->gains.k_i, t(hc[c]->gains.k_i));
    EXPECT_EQ(gc[c]->sample_time_s, t(hc[c]->sample_time_s));
    EXPECT_EQ(gc[c]->u_min_pct, t(hc[c]->u_min_pct));
    EXPECT_EQ(gc[c]->u_max_pct, t(hc[c]->u_max_pct));
    EXPECT_EQ(gc[c]->tracking_time_s, t(hc[c]->tracking_time_s));
  }
  EXPECT_EQ(g.u2_held_pct, t(h.u2_held_pct));
  EXPECT_EQ(g.reconfigure_on_alarm, h.reconfigure_on_alarm);
  EXPECT_EQ(g.sensor_reconfiguration, h.sensor_reconfiguration);
}

TEST(GeneratedTables, ParametersAreTheFdiConfiguration) {
  ExpectParametersAre(anfis_fdi::kFdiTables.params, Default().config.params);
  ExpectParametersAre(anfis_fdi_float::kFdiTables.params, Default().config.params);
  // MakeFdiParameters() is a constant expression: firmware gets the parameters in flash.
  static_assert(anfis_fdi::MakeFdiParameters().mmo_rewind_samples == anfis_fdi::kRewindSamples);
}

// Inputs of one observer: the training range is z = (x - offset) / scale in about [0, 1].
template <typename Rng>
void RandomInput(const SugenoView<double>& v, int regime, Rng* rng, double* x) {
  std::uniform_real_distribution<double> within(-0.25, 1.25), beyond(-50.0, 50.0);
  std::uniform_real_distribution<double> exponent(2.0, 300.0);
  std::bernoulli_distribution sign(0.5);
  for (std::size_t i = 0; i < v.num_inputs; ++i) {
    double z = regime == 0 ? within(*rng) : beyond(*rng);
    if (regime == 2) z = (sign(*rng) ? -1.0 : 1.0) * std::pow(10.0, exponent(*rng));
    x[i] = v.input_offsets[i] + v.input_scales[i] * z;
    if (!std::isfinite(x[i])) x[i] = z;
  }
}

TEST(GeneratedTables, ObserversMatchTheInterpreterOnRandomInputs) {
  constexpr int kSamples = 100000;
  for (std::size_t s = 0; s < 6; ++s) {
    const SugenoView<double> host = Default().set.model(s).View();
    const SugenoView<double>& gen = anfis_fdi::kFdiTables.observers[s]->model;
    std::vector<double> ws_h(
        runtime::SugenoWorkspaceSize(host.num_inputs, NumMfs(host), host.num_rules));
    std::vector<double> ws_g(ws_h.size());
    std::mt19937_64 rng(1000 + s);
    double max_diff[3] = {0, 0, 0};
    int ok = 0;
    for (int k = 0; k < kSamples; ++k) {
      // 80 % within the training range, 15 % beyond it, 5 % at huge magnitudes.
      const int regime = k % 20 < 16 ? 0 : (k % 20 < 19 ? 1 : 2);
      double x[runtime::kMaxSugenoInputs];
      RandomInput(host, regime, &rng, x);
      double y_h = 0, y_g = 0;
      const runtime::SugenoStatus st_h = runtime::SugenoEvaluate(host, x, ws_h.data(), &y_h);
      const runtime::SugenoStatus st_g = runtime::SugenoEvaluate(gen, x, ws_g.data(), &y_g);
      ASSERT_EQ(st_g, st_h) << FdiObserverNames()[s] << " sample " << k;
      if (st_h != runtime::SugenoStatus::kOk) continue;
      ++ok;
      const double d = std::fabs(y_g - y_h);
      ASSERT_LE(d, 1e-12) << FdiObserverNames()[s] << " sample " << k << ": " << y_g << " vs "
                          << y_h;
      max_diff[regime] = std::max(max_diff[regime], d);
    }
    EXPECT_GT(ok, kSamples * 95 / 100) << FdiObserverNames()[s];
    std::printf("%s: max |generated - interpreter| within %.3g, beyond %.3g, huge %.3g (%d ok)\n",
                FdiObserverNames()[s].c_str(), max_diff[0], max_diff[1], max_diff[2], ok);
  }
}

// The float build against the double interpreter on the same (float-representable) inputs,
// within the training range: the error of float parameters and float arithmetic.
TEST(GeneratedTables, FloatObserversStayCloseToTheDoubleInterpreter) {
  constexpr int kSamples = 100000;
  double worst = 0;
  for (std::size_t s = 0; s < 6; ++s) {
    const SugenoView<double> host = Default().set.model(s).View();
    const SugenoView<float>& gen = anfis_fdi_float::kFdiTables.observers[s]->model;
    std::vector<double> ws_h(
        runtime::SugenoWorkspaceSize(host.num_inputs, NumMfs(host), host.num_rules));
    std::vector<float> ws_g(ws_h.size());
    std::mt19937_64 rng(2000 + s);
    double max_err = 0;
    for (int k = 0; k < kSamples; ++k) {
      double x[runtime::kMaxSugenoInputs];
      float xf[runtime::kMaxSugenoInputs];
      RandomInput(host, 0, &rng, x);
      for (std::size_t i = 0; i < host.num_inputs; ++i) {
        xf[i] = static_cast<float>(x[i]);
        x[i] = static_cast<double>(xf[i]);
      }
      double y_h = 0;
      float y_g = 0;
      ASSERT_EQ(runtime::SugenoEvaluate(host, x, ws_h.data(), &y_h), runtime::SugenoStatus::kOk);
      ASSERT_EQ(runtime::SugenoEvaluate(gen, xf, ws_g.data(), &y_g), runtime::SugenoStatus::kOk);
      max_err = std::max(max_err, std::fabs(static_cast<double>(y_g) - y_h));
    }
    std::printf("%s: float max |error| %.3g cm over the training range\n",
                FdiObserverNames()[s].c_str(), max_err);
    worst = std::max(worst, max_err);
  }
  // Levels of 0-70 cm: float's relative 6e-8 gives about 4e-6 cm per rounding, but large
  // consequents cancel (coefficients of 50-100 on inputs of about 1). Measured for the default
  // models: 3e-5 ... 3e-4 cm per observer; an earlier x23 reached 8e-3 cm (printed above).
  EXPECT_LT(worst, 2e-2);
  EXPECT_GT(worst, 0.0);  // the float build really is float
}

TEST(GeneratedTables, CapacityIsTheLargestObserverAndEveryTableFits) {
  using Capacity = anfis_fdi::Capacity;
  std::size_t inputs = 0, mfs = 0, rules = 0, lag = 0;
  for (std::size_t s = 0; s < 6; ++s) {
    const ObserverTable<double>& t = Default().set.table(s);
    inputs = std::max(inputs, t.model.num_inputs);
    mfs = std::max(mfs, NumMfs(t.model));
    rules = std::max(rules, t.model.num_rules);
    for (std::size_t i = 0; i < t.model.num_inputs; ++i) {
      lag = std::max<std::size_t>(lag, t.regressors[i].lag);
    }
    EXPECT_TRUE(
        (runtime::ObserverTableFits<double, Capacity>(*anfis_fdi::kFdiTables.observers[s])));
    EXPECT_TRUE((runtime::ObserverTableFits<float, anfis_fdi_float::Capacity>(
        *anfis_fdi_float::kFdiTables.observers[s])));
  }
  EXPECT_EQ(Capacity::kMaxInputs, inputs);
  EXPECT_EQ(Capacity::kMaxMfs, mfs);
  EXPECT_EQ(Capacity::kMaxRules, rules);
  EXPECT_EQ(Capacity::kMaxLag, lag);
  EXPECT_EQ(anfis_fdi::kRewindSamples, Default().config.params.mmo_rewind_samples);
  static anfis_fdi::Fdi fdi;
  const double h[3] = {30.0, 20.0, 10.0};
  EXPECT_EQ(fdi.Init(anfis_fdi::kFdiTables, h, 30.0, 10.0), runtime::FdiInitStatus::kOk);
}

// sizeof of every generated array and table (the six observers and the one-step predictors the
// committed configuration names); the emitter's EmitSummary::table_bytes must agree.
#define ANFIS_OBSERVER_BYTES(ns, id)                                                   \
  (sizeof(ns::id##MfKinds) + sizeof(ns::id##MfParams) + sizeof(ns::id##Offsets) +      \
   sizeof(ns::id##Scales) + sizeof(ns::id##Consequents) + sizeof(ns::id##Regressors) + \
   sizeof(ns::id##InvScales) + sizeof(ns::id##InvWidths) + sizeof(ns::id))
#define ANFIS_FDI_BYTES(ns)                                                        \
  (ANFIS_OBSERVER_BYTES(ns, kX12) + ANFIS_OBSERVER_BYTES(ns, kX13) +               \
   ANFIS_OBSERVER_BYTES(ns, kX21) + ANFIS_OBSERVER_BYTES(ns, kX23) +               \
   ANFIS_OBSERVER_BYTES(ns, kX31) + ANFIS_OBSERVER_BYTES(ns, kX32) +               \
   ANFIS_OBSERVER_BYTES(ns, kX12OneStep) + ANFIS_OBSERVER_BYTES(ns, kX13OneStep) + \
   sizeof(ns::kFdiTables))

TEST(GeneratedTables, StaticFootprintIsWhatTheEmitterReports) {
  const std::size_t double_bytes = ANFIS_FDI_BYTES(anfis_fdi);
  const std::size_t float_bytes = ANFIS_FDI_BYTES(anfis_fdi_float);
  codegen::EmitOptions options;
  EXPECT_EQ(codegen::EmitFdi(Default().set, Default().config, options).table_bytes, double_bytes);
  options.scalar = codegen::Scalar::kFloat;
  EXPECT_EQ(codegen::EmitFdi(Default().set, Default().config, options).table_bytes, float_bytes);
  std::printf("generated tables: double %zu B (x23 %zu B, kFdiTables %zu B), float %zu B\n",
              double_bytes, ANFIS_OBSERVER_BYTES(anfis_fdi, kX23), sizeof(anfis_fdi::kFdiTables),
              float_bytes);
  std::printf(
      "sizeof(Fdi): double %zu B, float %zu B (21 observers of %zu / %zu B, a ring of "
      "%zu samples)\n",
      sizeof(anfis_fdi::Fdi), sizeof(anfis_fdi_float::Fdi), sizeof(anfis_fdi::Fdi::Observer),
      sizeof(anfis_fdi_float::Fdi::Observer), anfis_fdi::kRewindSamples + 1);
  ::testing::Test::RecordProperty("table_bytes_double", static_cast<int>(double_bytes));
  ::testing::Test::RecordProperty("table_bytes_float", static_cast<int>(float_bytes));
  ::testing::Test::RecordProperty("sizeof_fdi_double", static_cast<int>(sizeof(anfis_fdi::Fdi)));
  ::testing::Test::RecordProperty("sizeof_fdi_float",
                                  static_cast<int>(sizeof(anfis_fdi_float::Fdi)));
  // Float halves the numbers, not the pointers and enums.
  EXPECT_LT(float_bytes, double_bytes);
  EXPECT_GT(float_bytes, double_bytes / 2);
  EXPECT_LT(sizeof(anfis_fdi_float::Fdi), sizeof(anfis_fdi::Fdi));
}

}  // namespace
}  // namespace anfis
