// The models and inputs of the cross-checks against the real tools (issue 5 section 2): the six
// committed observers on rig data, and random grid and scatter models with Gaussian and bell MFs
// at points where rules fire. Shared by fuzzylite_crosscheck_test.cc and octave_crosscheck_test.cc.
//
// Every case is compared through its static copy (core/imex/static_model.h): the file holds that
// model's parameters exactly (17 digits), so the tools and our evaluator compute the same function
// of the same numbers and may differ by evaluation rounding only. The folding of the input scaling
// is a rounding of its own, checked against the original in tests/core/imex_*_test.cc.
//
// Where the points come from, and why:
// - Observers: the series-parallel regressor rows (core/model/observer_data.h) of the held-out test
// log
//   data/openloop-test-seed201.csv, every kRowStride-th row: what the observer sees on a rig. The
//   export's input ranges are the span of those rows (Octave's evalfis refuses inputs outside a
//   Range).
// - Random models: for each point a rule drawn at random and every input within one width of that
//   rule's MF centre, so that rule's firing strength is at least exp(-n/2) (Gaussian) or 2^-n
//   (bell). Points anywhere in the box are no fair comparison: where every rule weight underflows
//   in the tools' linear-space product the result is 0/0 (Octave errors, fuzzylite returns nan),
//   while our log-space normalisation (runtime/sugeno.h) still gives the nearest rule's output.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/imex/static_model.h"
#include "anfis/core/model/anfis_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/util/random.h"
#include "support/random_models.h"  // tests/core: RandomModel

namespace anfis::interop_test {

struct CrossCheckCase {
  std::string name;
  AnfisModel model;  // the static copy: identity scaling, what the .fis / .fll hold exactly
  imex::ExportOptions options;
  std::vector<std::vector<double>> points;  // inputs, in the model's input order and units
};

inline constexpr size_t kRowStride = 37;       // 292 of the ~10 800 rows of the test log
inline constexpr size_t kPointsPerModel = 40;  // per random model
inline constexpr int kRandomModelsPerKind = 3;

// |ours - theirs| allowed by the issue: 1e-12 relative, or 1e-15 absolute near zero outputs.
inline double Tolerance(double ours) { return std::fmax(1e-12 * std::fabs(ours), 1e-15); }

inline std::vector<CrossCheckCase> ObserverCases() {
  const std::string root = ANFIS_SOURCE_DIR;
  const std::vector<SourcedLog> logs = ReadLogs({root + "/data/openloop-test-seed201.csv"});
  std::vector<CrossCheckCase> cases;
  for (const char* name : {"x12", "x13", "x21", "x23", "x31", "x32"}) {
    const AnfisModel observer = LoadModel(root + "/models/observers/" + name + ".json");
    const SeriesParallelData d =
        MakeSeriesParallelData(observer.output(), ModelRegressors(observer), logs);
    CrossCheckCase c{name, imex::ToStaticModel(observer).model, {}, {}};
    for (size_t k = 0; k < d.data.num_rows; k += kRowStride) {
      c.points.emplace_back(d.data.Row(k), d.data.Row(k) + d.data.num_inputs);
    }
    for (size_t i = 0; i < d.data.num_inputs; ++i) {
      double lo = c.points[0][i], hi = lo;
      for (const auto& x : c.points) {
        lo = std::fmin(lo, x[i]);
        hi = std::fmax(hi, x[i]);
      }
      c.options.input_ranges.emplace_back(lo, hi);
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

// `integral_bell_shapes`: every bell slope b rounded to an integer >= 1, for Octave's toolkit,
// whose gbellmf refuses a non-integral b (MATLAB and fuzzylite take any b > 0).
inline std::vector<CrossCheckCase> RandomCases(unsigned seed, bool integral_bell_shapes) {
  Random rng(seed);
  std::vector<CrossCheckCase> cases;
  int index = 0;
  for (const bool grid : {true, false}) {
    for (const bool scaled : {false, true}) {
      for (int k = 0; k < kRandomModelsPerKind; ++k, ++index) {
        const AnfisModel original = imex::test::RandomModel(rng, grid, scaled, index);
        CrossCheckCase c{original.name(), imex::ToStaticModel(original).model, {}, {}};
        AnfisModel& m = c.model;
        for (size_t i = 0; integral_bell_shapes && i < m.num_inputs(); ++i) {
          for (size_t j = 0; j < m.mf_count(i); ++j) {
            const MembershipFunction mf = m.mf(i, j);
            if (mf.kind != runtime::MembershipKind::kGeneralizedBell) continue;
            m.set_mf(i, j,
                     MembershipFunction::Bell(mf.width, std::fmax(1.0, std::round(mf.shape)),
                                              mf.centre));
          }
        }
        for (size_t p = 0; p < kPointsPerModel; ++p) {
          const size_t r =
              static_cast<size_t>(rng.UniformInt(0, static_cast<int>(m.num_rules()) - 1));
          std::vector<double> x;
          for (size_t i = 0; i < m.num_inputs(); ++i) {
            const MembershipFunction mf = m.mf(i, m.RuleMf(r, i));
            x.push_back(mf.centre + mf.width * rng.Uniform(-1.0, 1.0));
          }
          c.points.push_back(std::move(x));
        }
        cases.push_back(std::move(c));
      }
    }
  }
  return cases;
}

inline std::vector<CrossCheckCase> AllCases(bool integral_bell_shapes) {
  std::vector<CrossCheckCase> cases = ObserverCases();
  for (CrossCheckCase& c : RandomCases(20261217, integral_bell_shapes)) {
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace anfis::interop_test
