// Structure search (issue 3, section 2; the paper's Table III "optimal numbers of membership
// functions"): a bounded, derivative-free global search with NLopt over a few structure variables
// of a model, e.g. the subtractive-clustering radius (which sets the number of rules = MFs per
// input of a scatter partition) and the depth of the regressor lags, minimising
//   J(v) = error(v) + parsimony_per_parameter * parameters(v)
// where error(v) is whatever the caller measures for the structure v (the observers use the
// free-run RMSE on validation logs, cm) and parameters(v) the trained model's parameter count.
// The penalty is stated in the units of the error per parameter (e.g. 5e-4 cm per parameter: 100
// parameters cost 0.05 cm), so that a larger model must buy its size with accuracy.
//
// Variables are continuous (bounded, quantised to `step` so that nearby points share one
// training) or integer (bounded, rounded to the nearest integer). The search runs NLopt's
// DIRECT-L (NLOPT_GN_DIRECT_L, deterministic: no random numbers) on the box normalised to [0, 1]^d
// for at most max_evaluations calls of the objective NLopt makes; a point that rounds to a
// structure already evaluated reuses its result (counted in the Summary, not re-trained), so the
// caller's evaluate() runs at most once per distinct structure. An evaluation that fails (returns
// ok = false, e.g. a diverging free run) gets J = +infinity-like penalty (failure_objective) and
// can never be selected while any candidate succeeded.
//
// Every distinct candidate is kept, in the order it was first evaluated, with its error, parameter
// count, objective and time: the Table III-style report lists them all.
// Determinism: the same space, options and a deterministic evaluate() give the same candidates in
// the same order and the same result. Nothing here prints; progress goes through a callback.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace anfis::trainer {

struct SearchVariable {
  std::string name;      // e.g. "radius", "sensor_lags"
  double lower = 0.0;    // inclusive bound
  double upper = 1.0;    // inclusive bound, > lower (== lower: a fixed variable)
  bool integer = false;  // rounded to the nearest integer (bounds must then be integers)
  double step = 0.0;     // continuous variables: quantisation step (> 0), e.g. 0.01
};

// One structure: the variable values after rounding / quantisation, in SearchVariable order.
using StructurePoint = std::vector<double>;

// What the caller measured for one structure.
struct StructureEvaluation {
  bool ok = true;          // false: the structure failed (e.g. diverged); `note` says why
  double error = 0.0;      // the measured error, caller's units (e.g. cm)
  size_t parameters = 0;   // parameters of the trained model
  size_t rules = 0;        // rules of the trained model (reported, not penalised)
  std::string note;        // a few words for the report, e.g. "diverged at 1951 s"
};

struct SearchCandidate {
  StructurePoint point;
  StructureEvaluation evaluation;
  double objective = 0.0;  // J(v), or failure_objective when !evaluation.ok
  double time_s = 0.0;     // wall time of evaluate(), s
  int index = 0;           // 0, 1, ... in order of first evaluation
};

struct StructureSearchOptions {
  int max_evaluations = 12;              // NLopt objective calls (>= 1), repeats included
  double parsimony_per_parameter = 0.0;  // penalty, units of the error per parameter (>= 0)
  double failure_objective = 1e9;        // J of a failed candidate (> any real objective)

  // Called after every *new* candidate (not for repeats), on the calling thread.
  std::function<void(const SearchCandidate&)> progress;

  bool IsValid(std::string* error) const;
};

struct StructureSearchSummary {
  std::vector<SearchCandidate> candidates;  // every distinct structure, in evaluation order
  int best = -1;              // index into candidates of the lowest objective; -1: none succeeded
  int nlopt_evaluations = 0;  // objective calls NLopt made
  int repeats = 0;            // calls that rounded to an already evaluated structure
  std::string termination;    // NLopt's result, e.g. "maximum evaluations reached"
  double total_time_s = 0.0;

  const SearchCandidate* Best() const { return best < 0 ? nullptr : &candidates[best]; }
};

// Checks the variables (names unique and non-empty, bounds finite and ordered, integer bounds
// integral, step > 0 for continuous variables that are not fixed).
bool IsValidSearchSpace(const std::vector<SearchVariable>& space, std::string* error);

// Rounds a point of the box to a structure: integers to the nearest integer, continuous values to
// lower + step * round((v - lower) / step), then clamped into [lower, upper].
StructurePoint RoundToStructure(const std::vector<SearchVariable>& space,
                                const std::vector<double>& values);

// Runs the search. Throws anfis::Error before any evaluation when the space or the options are
// invalid; an exception thrown by evaluate() ends the search and propagates.
StructureSearchSummary SearchStructure(
    const std::vector<SearchVariable>& space,
    const std::function<StructureEvaluation(const StructurePoint&)>& evaluate,
    const StructureSearchOptions& options);

}  // namespace anfis::trainer
