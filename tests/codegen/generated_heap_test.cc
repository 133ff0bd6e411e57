// The generated FDI as firmware runs it: no heap at all, from construction through Init to 10^5
// Step() calls on closed-loop inputs recorded beforehand, and a finite output for every finite
// input, huge magnitudes included.
//
// Heap accounting: tests/support/heap_counter.h (operator new in every form replaced, malloc,
// calloc and realloc of this binary's objects wrapped at link time). The counter is shown to
// count before it is trusted.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "anfis/validation/fdi_loop.h"
#include "anfis/validation/fdi_validation.h"
#include "fdi_recorder.h"
#include "fdi_tables.h"
#include "float_fdi_tables.h"
#include "support/heap_counter.h"

namespace anfis {
namespace {

using codegen_test::FdiSample;
using codegen_test::RecordingFdi;
using test::HeapCalls;

// Keeps allocations observable, so the compiler cannot elide a new/delete or malloc/free pair.
void* volatile g_sink = nullptr;

TEST(GeneratedHeap, TheCounterCountsEveryKindOfAllocation) {
  long before = HeapCalls();
  g_sink = std::malloc(24);
  std::free(g_sink);
  EXPECT_EQ(HeapCalls() - before, 1) << "malloc";
  before = HeapCalls();
  g_sink = std::calloc(3, 8);
  g_sink = std::realloc(g_sink, 64);
  std::free(g_sink);
  EXPECT_EQ(HeapCalls() - before, 2) << "calloc + realloc";
  before = HeapCalls();
  int* one = new int(7);
  g_sink = one;
  delete one;
  double* many = new double[16];
  g_sink = many;
  delete[] many;
  EXPECT_EQ(HeapCalls() - before, 2) << "new + new[]";
  before = HeapCalls();
  {
    std::vector<double> v(1000, 1.0);
    g_sink = v.data();
    std::string s(100, 'x');
    g_sink = &s[0];
  }
  EXPECT_EQ(HeapCalls() - before, 2) << "std::vector + std::string";
}

// One closed-loop run of the generated double FDI, recorded: the start, every input, every
// output.
struct Recording {
  double h_cm[3];
  double u1_pct, u2_pct;
  std::vector<runtime::FdiInput<double>> inputs;
  std::vector<FdiSample> samples;
};

std::vector<Recording> RecordScenarios() {
  const validation::ValidationSpec spec =
      validation::LoadValidationSpec("models/fdi-validation.json");
  std::vector<Recording> out;
  for (const validation::ValidationRun& run : spec.runs) {
    RecordingFdi rec(
        std::make_unique<validation::FdiInLoop<anfis_fdi::Fdi, double>>(&anfis_fdi::kFdiTables));
    validation::FdiRunOptions options = spec.run_options;
    options.keep_trace = false;
    validation::RunFdiScenario(run.scenario, &rec, options);
    Recording r;
    for (int i = 0; i < 3; ++i) r.h_cm[i] = rec.init_h_cm[i];
    r.u1_pct = rec.init_u1_pct;
    r.u2_pct = rec.init_u2_pct;
    r.inputs = std::move(rec.inputs);
    r.samples = std::move(rec.samples);
    out.push_back(std::move(r));
  }
  return out;
}

bool SameSample(const FdiSample& a, const FdiSample& b) {
  for (int i = 0; i < 6; ++i) {
    if (a.x_hat[i] != b.x_hat[i]) return false;
  }
  return a.f_act == b.f_act && a.candidate == b.candidate && a.alarm == b.alarm &&
         a.failed_sensor == b.failed_sensor && a.reconfigured == b.reconfigured &&
         a.u1_cmd_pct == b.u1_cmd_pct && a.u2_cmd_pct == b.u2_cmd_pct;
}

constexpr std::size_t kSteps = 100000;

TEST(GeneratedHeap, ConstructionInitAndStepsNeverAllocate) {
  const std::vector<Recording> recordings = RecordScenarios();
  std::size_t recorded = 0;
  for (const Recording& r : recordings) recorded += r.inputs.size();
  ASSERT_GT(recorded, 10000u);

  // The window: nothing below may allocate, gtest included (no assertion until it closes).
  std::size_t steps = 0, mismatches = 0, alarms = 0, inits_failed = 0;
  const long before = HeapCalls();
  {
    anfis_fdi::Fdi fdi;  // on the stack: ~8 KB
    while (steps < kSteps) {
      for (const Recording& r : recordings) {
        if (fdi.Init(anfis_fdi::kFdiTables, r.h_cm, r.u1_pct, r.u2_pct) !=
            runtime::FdiInitStatus::kOk) {
          ++inits_failed;
        }
        for (std::size_t k = 0; k < r.inputs.size(); ++k, ++steps) {
          const runtime::FdiOutput<double> out = fdi.Step(r.inputs[k]);
          const FdiSample s = FdiSample::Of(out);
          mismatches += !SameSample(s, r.samples[k]);
          alarms += out.alarm != runtime::ActuatorFault::kNone;
        }
      }
    }
  }
  const long during = HeapCalls() - before;
  EXPECT_EQ(during, 0) << "heap calls during construction + Init + " << steps << " steps";
  EXPECT_GE(steps, kSteps);
  EXPECT_EQ(inits_failed, 0u);
  // The replay is the recorded closed loop, sample for sample: the FDI is deterministic.
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(alarms, 0u);  // the fault scenarios' alarms were replayed too
}

TEST(GeneratedHeap, FloatBuildNeverAllocatesEither) {
  const std::vector<Recording> recordings = RecordScenarios();
  std::size_t steps = 0;
  double checksum = 0;
  const long before = HeapCalls();
  {
    anfis_fdi_float::Fdi fdi;
    while (steps < kSteps) {
      for (const Recording& r : recordings) {
        const float h[3] = {static_cast<float>(r.h_cm[0]), static_cast<float>(r.h_cm[1]),
                            static_cast<float>(r.h_cm[2])};
        fdi.Init(anfis_fdi_float::kFdiTables, h, static_cast<float>(r.u1_pct),
                 static_cast<float>(r.u2_pct));
        for (const runtime::FdiInput<double>& d : r.inputs) {
          runtime::FdiInput<float> in{};
          for (int i = 0; i < 3; ++i) in.h_cm[i] = static_cast<float>(d.h_cm[i]);
          in.u1_seen_pct = static_cast<float>(d.u1_seen_pct);
          in.u2_seen_pct = static_cast<float>(d.u2_seen_pct);
          in.u1_loop_ma = static_cast<float>(d.u1_loop_ma);
          in.h3_ref_cm = static_cast<float>(d.h3_ref_cm);
          checksum += static_cast<double>(fdi.Step(in).x_hat[0]);
          ++steps;
        }
      }
    }
  }
  EXPECT_EQ(HeapCalls() - before, 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

// Every scalar of one output.
template <typename T>
bool AllFinite(const runtime::FdiOutput<T>& o) {
  bool ok = std::isfinite(o.eta_a) && std::isfinite(o.detection) && std::isfinite(o.u1_cmd_pct) &&
            std::isfinite(o.u2_cmd_pct);
  for (int s = 0; s < 6; ++s) ok = ok && std::isfinite(o.x_hat[s]);
  for (int i = 0; i < 3; ++i) {
    ok = ok && std::isfinite(o.x_feedback_cm[i]);
    for (int m = 0; m < 3; ++m) {
      ok = ok && std::isfinite(o.sensor[i].f[m]) && std::isfinite(o.sensor[i].eta[m]);
    }
    for (int m = 0; m < 4; ++m) {
      ok = ok && std::isfinite(o.mmo_estimate[i][m]) && std::isfinite(o.mmo[i].f[m]);
    }
  }
  return ok;
}

// A finite T: plausible most of the time, otherwise huge, tiny, zero or the extremes.
template <typename T, typename Rng>
T RandomFinite(Rng* rng, T plausible_lo, T plausible_hi) {
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double max = static_cast<double>(std::numeric_limits<T>::max());
  const double sign = unit(*rng) < 0.5 ? -1.0 : 1.0;
  switch (kind(*rng)) {
    case 0:
      return static_cast<T>(sign * max);
    case 1:
      return static_cast<T>(sign * max * unit(*rng));
    case 2:
      return static_cast<T>(sign * std::pow(10.0, unit(*rng) * std::log10(max)));
    case 3:
      return static_cast<T>(sign * static_cast<double>(std::numeric_limits<T>::denorm_min()));
    case 4:
      return T(0);
    default:
      return static_cast<T>(static_cast<double>(plausible_lo) +
                            unit(*rng) * static_cast<double>(plausible_hi - plausible_lo));
  }
}

template <typename Fdi, typename T>
void ExpectFiniteForFiniteInputs(const runtime::FdiTables<T>& tables, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  static Fdi fdi;
  std::size_t bad = 0, first_bad = 0, inits = 0;
  const long before = HeapCalls();
  for (std::size_t k = 0; k < 40000; ++k) {
    if (k % 2000 == 0) {
      T h[3];
      for (T& v : h) v = RandomFinite<T>(&rng, T(0), T(60));
      if (fdi.Init(tables, h, RandomFinite<T>(&rng, T(0), T(100)),
                   RandomFinite<T>(&rng, T(0), T(100))) == runtime::FdiInitStatus::kOk) {
        ++inits;
      }
    }
    runtime::FdiInput<T> in{};
    for (T& v : in.h_cm) v = RandomFinite<T>(&rng, T(0), T(60));
    in.u1_seen_pct = RandomFinite<T>(&rng, T(0), T(100));
    in.u2_seen_pct = RandomFinite<T>(&rng, T(0), T(100));
    in.u1_loop_ma = RandomFinite<T>(&rng, T(3), T(20));
    in.h3_ref_cm = RandomFinite<T>(&rng, T(5), T(40));
    if (!AllFinite(fdi.Step(in)) && bad++ == 0) first_bad = k;
  }
  EXPECT_EQ(HeapCalls() - before, 0);
  EXPECT_EQ(inits, 20u);  // every finite start is accepted
  EXPECT_EQ(bad, 0u) << "first non-finite output at step " << first_bad;
}

TEST(GeneratedHeap, EveryOutputIsFiniteForFiniteInputsDouble) {
  ExpectFiniteForFiniteInputs<anfis_fdi::Fdi, double>(anfis_fdi::kFdiTables, 7);
}

TEST(GeneratedHeap, EveryOutputIsFiniteForFiniteInputsFloat) {
  ExpectFiniteForFiniteInputs<anfis_fdi_float::Fdi, float>(anfis_fdi_float::kFdiTables, 8);
}

}  // namespace
}  // namespace anfis
