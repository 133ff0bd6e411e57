// The common ground of the exchange formats (MATLAB .fis, fuzzylite FLL): a static first-order
// Sugeno model over the inputs in their own units, and what our models hold beyond that.
//
// Our models evaluate the MFs and consequents on scaled inputs z_i = (x_i - o_i) / s_i
// (runtime/sugeno.h); the formats have no scaling, so it is folded in:
//   Gaussian   c' = o + s c, sigma' = s sigma
//   bell       c' = o + s c, a' = s a, b' = b
//   consequent p'_i = p_i / s_i, q' = q - sum_i p_i o_i / s_i
// which is the same function in real arithmetic and differs by rounding only (a model with the
// identity scaling converts exactly). Lags, recurrence, the sample time and the provenance have no
// place in either format: the static copy drops them and says so.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "anfis/core/model/anfis_model.h"

namespace anfis::imex {

struct StaticModel {
  AnfisModel model;                  // kStatic, identity scaling, same names, rules and MF kinds
  std::vector<std::string> dropped;  // one line per thing the static copy leaves out
};

// The static copy of a valid model (throws Error for an invalid one).
StaticModel ToStaticModel(const AnfisModel& model);

// A plausible [min, max] for each input, in its own units: the hull of c' +- 3 sigma' (or +- 3 a')
// over the input's MFs. The formats require a range; evaluation does not use it (Octave's evalfis
// refuses inputs outside it).
std::vector<std::pair<double, double>> InputRanges(const AnfisModel& static_model);

// What an export writes that the formats require and evaluation ignores.
struct ExportOptions {
  // The [min, max] of each input written as its Range / range line, in the inputs' own units:
  // typically the span of the data the model was trained on (`anfis export --ranges-from`), which
  // is where the model is meant to be used and what Octave's evalfis will accept. Empty: the
  // heuristic InputRanges(), which for a wide MF can reach far beyond the operating range.
  std::vector<std::pair<double, double>> input_ranges;
};

// The input ranges an export of `static_model` writes: options.input_ranges when given, else
// InputRanges(). Throws Error at "input_ranges" (or "input_ranges/<i>") unless there is one range
// per input, each finite with min <= max.
std::vector<std::pair<double, double>> ExportRanges(const AnfisModel& static_model,
                                                    const ExportOptions& options);

}  // namespace anfis::imex
