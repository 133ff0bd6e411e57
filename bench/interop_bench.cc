// Runtime against fuzzylite (issue 5 section 3): ns per evaluation of one first-order Sugeno
// model, eqs. (10)-(15), side by side in one run, on the same 10^6 input vectors:
//   - fuzzylite 6.0: the engine of our FLL export (imex::WriteFll, fl::FllImporter), with
//     fl::fuzzylite::setMachEps(0) so that no rule of small firing strength is dropped;
//   - our generic interpreter: AnfisModel::Evaluate (std::vector in, workspace allocated per call),
//     runtime::SugenoEvaluate over the model's std::vector tables with a reused workspace, and
//     runtime::SugenoEvaluateFast over the same tables with the reciprocals (what the FDI's
//     interpreter runs);
//   - the generated code (`anfis emit --model`, bench/CMakeLists.txt) in double and float;
//   - a hand-written fused loop: per rule one pass over the inputs, one exp, y = sum w f / sum w.
// The model: models/examples/mackey_glass_scatter20.json, 3 inputs, 20 rules, scatter partition,
// Gaussian MFs, trained by `anfis fit` on Jang's Mackey-Glass data
// (scripts/make-bench-model.sh). Inputs: a rule drawn uniformly, then each input at that rule's
// MF centre plus a normal deviate of its width, within the training range (core/util/random.h,
// fixed seed), so the rules fire. Before timing, the outputs of fuzzylite, every interpreter, the
// generated double code and the fused loop are checked against AnfisModel::Evaluate on all 10^6
// vectors to 1e-12 relative to the size of the terms of eq. (15), sum_r wbar_r |f_r| (the program
// exits with a message if not; the plain relative difference to |y| is printed as well); float's
// largest error is a counter. After the run a table of the medians (or the single runs) gives
// ns/eval and the ratios fuzzylite / generated and generated / fused. Run from the repository root.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/imex/fll_format.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/util/random.h"
#include "anfis/runtime/sugeno.h"
#include "anfis/runtime/sugeno_fast.h"
#include "mg_float_model.h"  // generated, float, namespace bench_mg_float
#include "mg_model.h"        // generated, double, namespace bench_mg

namespace {

constexpr char kModelPath[] = "models/examples/mackey_glass_scatter20.json";
constexpr std::size_t kNumVectors = 1000000;
constexpr std::uint64_t kSeed = 20261217;
constexpr double kTolerance = 1e-12;  // relative to eq. (15)'s terms, against AnfisModel::Evaluate

struct Fixture {
  anfis::AnfisModel model;
  std::size_t n = 0;
  std::vector<double> x;           // [kNumVectors * n], row-major
  std::vector<float> xf;           // the same, rounded to float
  std::vector<double> reference;   // AnfisModel::Evaluate of every row
  std::vector<double> term_scale;  // sum_r wbar_r |f_r| of every row (eq. (15)'s terms)
  // The interpreter's fast-path reciprocals, as the FDI's host tables hold them.
  std::vector<double> inv_scales, inv_widths;
  // fuzzylite
  std::unique_ptr<fl::Engine> engine;
  std::vector<fl::InputVariable*> fl_inputs;
  fl::OutputVariable* fl_output = nullptr;
  // The fused loop's tables, rule-major: c and 1 / sigma in z units, p_0 ... p_{n-1}, q.
  std::vector<double> offset, inv_scale, centre, inv_sigma, p;
};

double Fuzzylite(Fixture& f, const double* x) {
  for (std::size_t i = 0; i < f.n; ++i) f.fl_inputs[i]->setValue(x[i]);
  f.engine->process();
  return f.fl_output->getValue();
}

// The fused loop, eqs. (11)-(15) with nothing else: no log space, no clamp, no status.
inline double Fused(const Fixture& f, const double* x) {
  const std::size_t n = f.n, rules = f.model.num_rules();
  double z[8];
  for (std::size_t i = 0; i < n; ++i) z[i] = (x[i] - f.offset[i]) * f.inv_scale[i];
  double num = 0, den = 0;
  for (std::size_t r = 0; r < rules; ++r) {
    const double* c = &f.centre[r * n];
    const double* si = &f.inv_sigma[r * n];
    const double* p = &f.p[r * (n + 1)];
    double s = 0, y = p[n];
    for (std::size_t i = 0; i < n; ++i) {
      const double d = (z[i] - c[i]) * si[i];
      s += d * d;
      y += p[i] * z[i];
    }
    const double w = std::exp(-0.5 * s);
    num += w * y;
    den += w;
  }
  return num / den;
}

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "interop_bench: %s\n", what.c_str());
  std::exit(1);
}

Fixture& TheFixture() {
  static Fixture* fixture = [] {
    auto* f = new Fixture;
    f->model = anfis::LoadModel(kModelPath);
    const anfis::AnfisModel& m = f->model;
    f->n = m.num_inputs();
    if (f->n != bench_mg::kNumInputs || m.num_rules() != bench_mg::kNumRules || f->n > 8) {
      Fail("the generated code is not of " + std::string(kModelPath));
    }
    // Inputs where the rules fire: rule r uniform, z_i = c_ri + sigma_ri N(0, 1) redrawn until
    // it lies in the training range z in [0, 1] (the trainer's scaling maps the data's [min, max]
    // onto it; a rule whose MF on an input has drifted wide, e.g. c = 63, sigma = 90, then gets
    // about uniform draws there), x_i = offset_i + scale_i z_i.
    anfis::Random rng(kSeed);
    f->x.resize(kNumVectors * f->n);
    for (std::size_t k = 0; k < kNumVectors; ++k) {
      const auto r =
          static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(m.num_rules()) - 1));
      for (std::size_t i = 0; i < f->n; ++i) {
        const anfis::MembershipFunction mf = m.mf(i, m.RuleMf(r, i));
        double z = -1;
        while (!(z >= 0.0 && z <= 1.0)) z = mf.centre + mf.width * rng.Normal();
        f->x[k * f->n + i] = m.offset(i) + m.scale(i) * z;
      }
    }
    f->xf.assign(f->x.begin(), f->x.end());
    f->reference.resize(kNumVectors);
    std::vector<double> row(f->n);
    for (std::size_t k = 0; k < kNumVectors; ++k) {
      std::copy(&f->x[k * f->n], &f->x[(k + 1) * f->n], row.begin());
      f->reference[k] = m.Evaluate(row);
      const std::vector<double> wbar = m.NormalizedFiringStrengths(row);
      double terms = 0;
      for (std::size_t r = 0; r < m.num_rules(); ++r) {
        double y = m.constant(r);
        for (std::size_t i = 0; i < f->n; ++i) {
          y += m.coefficient(r, i) * (row[i] - m.offset(i)) / m.scale(i);
        }
        terms += wbar[r] * std::fabs(y);
      }
      f->term_scale.push_back(terms);
    }
    f->inv_scales.resize(f->n);
    f->inv_widths.resize(m.num_mfs());
    if (!anfis::runtime::ComputeSugenoReciprocals(m.View(), f->inv_scales.data(),
                                                  f->inv_widths.data())) {
      Fail("the model has no fast path (bell MFs?)");
    }

    fl::fuzzylite::setMachEps(0.0);
    f->engine.reset(fl::FllImporter().fromString(anfis::imex::WriteFll(m).text));
    std::string status;
    if (!f->engine->isReady(&status)) Fail("fuzzylite engine not ready: " + status);
    for (std::size_t i = 0; i < f->n; ++i) f->fl_inputs.push_back(f->engine->getInputVariable(i));
    f->fl_output = f->engine->getOutputVariable(0);

    for (std::size_t i = 0; i < f->n; ++i) {
      f->offset.push_back(m.offset(i));
      f->inv_scale.push_back(1.0 / m.scale(i));
    }
    for (std::size_t r = 0; r < m.num_rules(); ++r) {
      for (std::size_t i = 0; i < f->n; ++i) {
        const anfis::MembershipFunction mf = m.mf(i, m.RuleMf(r, i));
        f->centre.push_back(mf.centre);
        f->inv_sigma.push_back(1.0 / mf.width);
      }
      for (std::size_t i = 0; i < f->n; ++i) f->p.push_back(m.coefficient(r, i));
      f->p.push_back(m.constant(r));
    }
    return f;
  }();
  return *fixture;
}

// How far `eval` is from the reference over every vector: relative to |y|, and relative to the
// size of the terms of eq. (15), sum_r wbar_r |f_r| (Fixture::term_scale). The second is what
// rounding bounds: off the data's manifold (each input drawn on its own) the consequents cancel
// and y may be near 0, where a difference of one ulp of the terms is many ulp of y.
struct Difference {
  double relative = 0;           // max |y - ref| / |ref|
  double relative_to_terms = 0;  // max |y - ref| / sum_r wbar_r |f_r|
  std::size_t beyond = 0;        // vectors with |y - ref| / |ref| > kTolerance
};

template <typename Eval>
Difference Compare(const Fixture& f, Eval eval) {
  Difference r;
  for (std::size_t k = 0; k < kNumVectors; ++k) {
    const double d = std::fabs(eval(&f.x[k * f.n]) - f.reference[k]);
    const double rel = d / std::max(std::fabs(f.reference[k]), 1e-300);
    const double rel_terms = d / std::max(f.term_scale[k], 1e-300);
    if (!(rel <= r.relative)) r.relative = rel;  // NaN sticks
    if (!(rel_terms <= r.relative_to_terms)) r.relative_to_terms = rel_terms;
    if (!(rel <= kTolerance)) ++r.beyond;
  }
  return r;
}

struct Agreement {
  Difference fuzzylite, runtime, runtime_fast, generated, fused;
  double float_abs = 0, float_rel = 0;
};

// The check before any timing: every double implementation within kTolerance of the reference,
// relative to the size of the terms of eq. (15); the plain relative difference is printed too.
const Agreement& TheAgreement() {
  static const Agreement a = [] {
    Fixture& f = TheFixture();
    const anfis::runtime::SugenoView<double> v = f.model.View();
    const anfis::runtime::SugenoReciprocals<double> rec{f.inv_scales.data(), f.inv_widths.data()};
    std::vector<double> ws(bench_mg::kWorkspaceSize);
    Agreement r;
    r.fuzzylite = Compare(f, [&f](const double* x) { return Fuzzylite(f, x); });
    r.runtime = Compare(f, [&](const double* x) {
      double y = NAN;
      anfis::runtime::SugenoEvaluate(v, x, ws.data(), &y);
      return y;
    });
    r.runtime_fast = Compare(f, [&](const double* x) {
      double y = NAN;
      anfis::runtime::SugenoEvaluateFast(v, rec, x, ws.data(), &y);
      return y;
    });
    r.generated = Compare(f, [&](const double* x) {
      double y = NAN;
      bench_mg::Evaluate(x, ws.data(), &y);
      return y;
    });
    r.fused = Compare(f, [&f](const double* x) { return Fused(f, x); });
    // Float: the float build on the float inputs against the double reference on the same
    // (float-representable) inputs.
    float wsf[bench_mg_float::kWorkspaceSize];
    std::vector<double> row(f.n);
    for (std::size_t k = 0; k < kNumVectors; ++k) {
      float y = NAN;
      bench_mg_float::Evaluate(&f.xf[k * f.n], wsf, &y);
      for (std::size_t i = 0; i < f.n; ++i) row[i] = static_cast<double>(f.xf[k * f.n + i]);
      const double ref = f.model.Evaluate(row);
      const double d = std::fabs(static_cast<double>(y) - ref);
      r.float_abs = std::max(r.float_abs, d);
      r.float_rel = std::max(r.float_rel, d / std::max(std::fabs(ref), 1e-300));
    }
    std::printf("agreement with AnfisModel::Evaluate over %zu vectors, y in [%.3g, %.3g]:\n",
                kNumVectors, *std::min_element(f.reference.begin(), f.reference.end()),
                *std::max_element(f.reference.begin(), f.reference.end()));
    const std::pair<const char*, const Difference*> rows[] = {
        {"fuzzylite", &r.fuzzylite},
        {"SugenoEvaluate", &r.runtime},
        {"SugenoEvaluateFast", &r.runtime_fast},
        {"generated double", &r.generated},
        {"fused loop", &r.fused}};
    bool ok = true;
    for (const auto& [name, d] : rows) {
      std::printf("  %-20s max |d| / terms %.3g, max |d| / |y| %.3g (%zu vectors beyond 1e-12)\n",
                  name, d->relative_to_terms, d->relative, d->beyond);
      ok = ok && d->relative_to_terms <= kTolerance;
    }
    std::printf("  generated float      max |error| %.3g (relative %.3g)\n", r.float_abs,
                r.float_rel);
    if (!ok) Fail("outputs disagree beyond 1e-12 (relative to the terms); not timing");
    return r;
  }();
  return a;
}

// One evaluation per iteration, cycling through the vectors.
template <typename Eval>
void Time(benchmark::State& state, Eval eval) {
  TheAgreement();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(eval(k));
    if (++k == kNumVectors) k = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Fuzzylite(benchmark::State& state) {
  Fixture& f = TheFixture();
  Time(state, [&f](std::size_t k) { return Fuzzylite(f, &f.x[k * f.n]); });
}
BENCHMARK(BM_Fuzzylite)->Unit(benchmark::kNanosecond);

void BM_InterpreterModelEvaluate(benchmark::State& state) {
  Fixture& f = TheFixture();
  std::vector<double> row(f.n);
  Time(state, [&f, &row](std::size_t k) {
    std::copy(&f.x[k * f.n], &f.x[(k + 1) * f.n], row.begin());
    return f.model.Evaluate(row);
  });
}
BENCHMARK(BM_InterpreterModelEvaluate)->Unit(benchmark::kNanosecond);

void BM_InterpreterSugenoEvaluate(benchmark::State& state) {
  Fixture& f = TheFixture();
  const anfis::runtime::SugenoView<double> v = f.model.View();
  std::vector<double> ws(bench_mg::kWorkspaceSize);
  Time(state, [&](std::size_t k) {
    double y = 0;
    anfis::runtime::SugenoEvaluate(v, &f.x[k * f.n], ws.data(), &y);
    return y;
  });
}
BENCHMARK(BM_InterpreterSugenoEvaluate)->Unit(benchmark::kNanosecond);

void BM_InterpreterSugenoEvaluateFast(benchmark::State& state) {
  Fixture& f = TheFixture();
  const anfis::runtime::SugenoView<double> v = f.model.View();
  const anfis::runtime::SugenoReciprocals<double> rec{f.inv_scales.data(), f.inv_widths.data()};
  std::vector<double> ws(bench_mg::kWorkspaceSize);
  Time(state, [&](std::size_t k) {
    double y = 0;
    anfis::runtime::SugenoEvaluateFast(v, rec, &f.x[k * f.n], ws.data(), &y);
    return y;
  });
}
BENCHMARK(BM_InterpreterSugenoEvaluateFast)->Unit(benchmark::kNanosecond);

void BM_GeneratedDouble(benchmark::State& state) {
  Fixture& f = TheFixture();
  double ws[bench_mg::kWorkspaceSize];
  Time(state, [&](std::size_t k) {
    double y = 0;
    bench_mg::Evaluate(&f.x[k * f.n], ws, &y);
    return y;
  });
}
BENCHMARK(BM_GeneratedDouble)->Unit(benchmark::kNanosecond);

void BM_GeneratedFloat(benchmark::State& state) {
  Fixture& f = TheFixture();
  float ws[bench_mg_float::kWorkspaceSize];
  Time(state, [&](std::size_t k) {
    float y = 0;
    bench_mg_float::Evaluate(&f.xf[k * f.n], ws, &y);
    return y;
  });
  state.counters["float_max_abs_error"] = TheAgreement().float_abs;
  state.counters["float_max_rel_error"] = TheAgreement().float_rel;
}
BENCHMARK(BM_GeneratedFloat)->Unit(benchmark::kNanosecond);

void BM_FusedLoop(benchmark::State& state) {
  Fixture& f = TheFixture();
  Time(state, [&f](std::size_t k) { return Fused(f, &f.x[k * f.n]); });
}
BENCHMARK(BM_FusedLoop)->Unit(benchmark::kNanosecond);

// The console output plus, per benchmark, the times to summarise (CPU and real, ns per
// evaluation): the median when repetitions are reported as aggregates, else the last run.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  struct Times {
    double cpu = NAN, real = NAN;
  };
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const std::string name = run.run_name.function_name;
      const Times t{run.GetAdjustedCPUTime(), run.GetAdjustedRealTime()};
      if (run.run_type == Run::RT_Aggregate) {
        if (run.aggregate_name == "median") median_[name] = t;
      } else {
        last_[name] = t;
      }
    }
  }
  Times Get(const std::string& name) const {
    const auto m = median_.find(name);
    if (m != median_.end()) return m->second;
    const auto l = last_.find(name);
    return l != last_.end() ? l->second : Times{};
  }

 private:
  std::map<std::string, Times> median_, last_;
};

}  // namespace

// The summary uses CPU time: on a machine shared with other jobs the real time also counts the
// waits for a core (both are printed).
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\n%-34s %12s %12s\n", "ns/eval (median)", "CPU", "real");
  for (const char* name : {"BM_Fuzzylite", "BM_InterpreterModelEvaluate",
                           "BM_InterpreterSugenoEvaluate", "BM_InterpreterSugenoEvaluateFast",
                           "BM_GeneratedDouble", "BM_GeneratedFloat", "BM_FusedLoop"}) {
    const SummaryReporter::Times t = reporter.Get(name);
    std::printf("%-34s %12.1f %12.1f\n", name, t.cpu, t.real);
  }
  const double fuzzy = reporter.Get("BM_Fuzzylite").cpu;
  const double gen = reporter.Get("BM_GeneratedDouble").cpu;
  const double genf = reporter.Get("BM_GeneratedFloat").cpu;
  const double fused = reporter.Get("BM_FusedLoop").cpu;
  std::printf(
      "CPU time: fuzzylite / generated double %.1f (target >= 10), generated double / fused %.2f "
      "(target <= 1.5), generated float / fused %.2f, fuzzylite / generated float %.1f\n",
      fuzzy / gen, gen / fused, genf / fused, fuzzy / genf);
  benchmark::Shutdown();
  return 0;
}
