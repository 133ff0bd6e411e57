#include "anfis/trainer/structure_search.h"

#include <nlopt.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <set>
#include <type_traits>
#include <utility>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::trainer {
namespace {

constexpr char kWhere[] = "structure search";

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string TerminationString(nlopt_result result) {
  switch (result) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "objective stop value reached";
    case NLOPT_FTOL_REACHED:
      return "objective tolerance reached";
    case NLOPT_XTOL_REACHED:
      return "box subdivided to the limit (x tolerance reached)";
    case NLOPT_MAXEVAL_REACHED:
      return "maximum evaluations reached";
    case NLOPT_MAXTIME_REACHED:
      return "maximum time reached";
    case NLOPT_FAILURE:
      return "NLopt failure";
    case NLOPT_INVALID_ARGS:
      return "NLopt rejected its arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "NLopt ran out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "limited by roundoff";
    case NLOPT_FORCED_STOP:
      return "forced stop";
    default:
      return "NLopt result " + std::to_string(static_cast<int>(result));
  }
}

struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

// State shared with the NLopt callback. NLopt's C code must never see a C++ exception, so the
// callback parks any exception in `pending` and asks NLopt to stop.
class SearchState {
 public:
  SearchState(const std::vector<SearchVariable>& space,
              const std::function<StructureEvaluation(const StructurePoint&)>& evaluate,
              const StructureSearchOptions& options, StructureSearchSummary* summary)
      : space_(space), evaluate_(evaluate), options_(options), summary_(summary) {
    for (size_t i = 0; i < space_.size(); ++i) {
      if (space_[i].upper > space_[i].lower) free_.push_back(i);
    }
  }

  const std::vector<size_t>& free_variables() const { return free_; }

  // J for the point of the normalised box x in [0, 1]^d.
  double Objective(const double* x) {
    std::vector<double> values(space_.size());
    for (size_t i = 0; i < space_.size(); ++i) values[i] = space_[i].lower;
    for (size_t k = 0; k < free_.size(); ++k) {
      const SearchVariable& v = space_[free_[k]];
      values[free_[k]] = v.lower + x[k] * (v.upper - v.lower);
    }
    return ObjectiveOfStructure(RoundToStructure(space_, values));
  }

  double ObjectiveOfStructure(const StructurePoint& point) {
    ++summary_->nlopt_evaluations;
    const auto known = seen_.find(point);
    if (known != seen_.end()) {
      ++summary_->repeats;
      return summary_->candidates[known->second].objective;
    }
    SearchCandidate candidate;
    candidate.point = point;
    candidate.index = static_cast<int>(summary_->candidates.size());
    const Clock::time_point start = Clock::now();
    candidate.evaluation = evaluate_(point);
    candidate.time_s = SecondsSince(start);
    StructureEvaluation& e = candidate.evaluation;
    if (e.ok && !std::isfinite(e.error)) {
      // A NaN error would poison the comparison of candidates; it is a failed structure.
      e.ok = false;
      e.note = e.note.empty() ? "non-finite error" : e.note + "; non-finite error";
    }
    candidate.objective =
        e.ok ? e.error + options_.parsimony_per_parameter * static_cast<double>(e.parameters)
             : options_.failure_objective;
    if (e.ok && !std::isfinite(candidate.objective)) {
      e.ok = false;
      e.note = e.note.empty() ? "non-finite objective" : e.note + "; non-finite objective";
      candidate.objective = options_.failure_objective;
    }
    seen_.emplace(point, summary_->candidates.size());
    summary_->candidates.push_back(std::move(candidate));
    const SearchCandidate& added = summary_->candidates.back();
    if (added.evaluation.ok) {
      // Strictly lower only: ties go to the earlier candidate.
      if (summary_->best < 0 || added.objective < summary_->candidates[summary_->best].objective) {
        summary_->best = added.index;
      }
    }
    if (options_.progress) options_.progress(added);
    return added.objective;
  }

  static double Callback(unsigned n, const double* x, double* gradient, void* data) {
    (void)n;
    (void)gradient;  // DIRECT is derivative-free: NLopt never asks for it
    auto* self = static_cast<SearchState*>(data);
    if (self->pending_) return self->options_.failure_objective;
    try {
      return self->Objective(x);
    } catch (...) {
      self->pending_ = std::current_exception();
      nlopt_force_stop(self->opt_);
      return self->options_.failure_objective;
    }
  }

  void set_opt(nlopt_opt opt) { opt_ = opt; }
  std::exception_ptr pending() const { return pending_; }

 private:
  const std::vector<SearchVariable>& space_;
  const std::function<StructureEvaluation(const StructurePoint&)>& evaluate_;
  const StructureSearchOptions& options_;
  StructureSearchSummary* summary_;
  std::vector<size_t> free_;  // indices of the non-fixed variables, the NLopt dimensions
  std::map<StructurePoint, size_t> seen_;  // rounding is deterministic: exact keys suffice
  nlopt_opt opt_ = nullptr;
  std::exception_ptr pending_;
};

}  // namespace

bool StructureSearchOptions::IsValid(std::string* error) const {
  std::string e;
  if (max_evaluations < 1) {
    e = "max_evaluations must be >= 1";
  } else if (!(parsimony_per_parameter >= 0.0) || !std::isfinite(parsimony_per_parameter)) {
    e = "parsimony_per_parameter must be finite and >= 0";
  } else if (!std::isfinite(failure_objective)) {
    // DIRECT compares objective values and needs them finite.
    e = "failure_objective must be finite";
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

bool IsValidSearchSpace(const std::vector<SearchVariable>& space, std::string* error) {
  std::string e;
  std::set<std::string> names;
  for (size_t i = 0; i < space.size() && e.empty(); ++i) {
    const SearchVariable& v = space[i];
    const std::string name =
        v.name.empty() ? "variable " + std::to_string(i) : SingleQuoted(v.name);
    if (v.name.empty()) {
      e = name + " has an empty name";
    } else if (!names.insert(v.name).second) {
      e = "variable name " + name + " is used twice";
    } else if (!std::isfinite(v.lower) || !std::isfinite(v.upper)) {
      e = name + ": bounds must be finite";
    } else if (v.lower > v.upper) {
      e = name + ": lower bound " + FormatMaxDigits(v.lower) + " > upper bound " +
          FormatMaxDigits(v.upper);
    } else if (v.integer && (std::floor(v.lower) != v.lower || std::floor(v.upper) != v.upper)) {
      e = name + ": an integer variable needs integral bounds, got [" + FormatMaxDigits(v.lower) +
          ", " + FormatMaxDigits(v.upper) + "]";
    } else if (!v.integer && v.upper > v.lower && (!(v.step > 0.0) || !std::isfinite(v.step))) {
      e = name + ": a continuous variable needs a finite step > 0, got " + FormatMaxDigits(v.step);
    }
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

StructurePoint RoundToStructure(const std::vector<SearchVariable>& space,
                                const std::vector<double>& values) {
  if (values.size() != space.size()) {
    throw Error(kWhere, "a point with " + std::to_string(values.size()) + " values for " +
                            std::to_string(space.size()) + " variables");
  }
  StructurePoint point(space.size());
  for (size_t i = 0; i < space.size(); ++i) {
    const SearchVariable& v = space[i];
    if (!std::isfinite(values[i])) {
      throw Error(kWhere, "variable " + SingleQuoted(v.name) + ": non-finite value " +
                              FormatMaxDigits(values[i]));
    }
    double r = values[i];
    if (v.integer) {
      r = std::round(r);
    } else if (v.step > 0.0) {
      r = v.lower + v.step * std::round((r - v.lower) / v.step);
    }
    // A fixed variable (lower == upper) ends here whatever its step.
    if (r < v.lower) r = v.lower;
    if (r > v.upper) r = v.upper;
    point[i] = r;
  }
  return point;
}

StructureSearchSummary SearchStructure(
    const std::vector<SearchVariable>& space,
    const std::function<StructureEvaluation(const StructurePoint&)>& evaluate,
    const StructureSearchOptions& options) {
  std::string error;
  if (!IsValidSearchSpace(space, &error)) throw Error(kWhere, "invalid search space: " + error);
  if (!options.IsValid(&error)) throw Error(kWhere, "invalid options: " + error);
  if (!evaluate) throw Error(kWhere, "no evaluate function");

  const Clock::time_point start = Clock::now();
  StructureSearchSummary summary;
  SearchState state(space, evaluate, options, &summary);
  const std::vector<size_t>& free = state.free_variables();

  if (free.empty()) {
    // Nothing to search: the one structure is evaluated once, exceptions propagate directly.
    state.Objective(nullptr);
    summary.termination = "all variables fixed: the single structure evaluated";
    summary.total_time_s = SecondsSince(start);
    return summary;
  }

  const unsigned d = static_cast<unsigned>(free.size());
  NloptHandle opt(nlopt_create(NLOPT_GN_DIRECT_L, d));
  if (!opt) throw Error(kWhere, "NLopt could not create the DIRECT-L optimiser");
  state.set_opt(opt.get());
  if (nlopt_set_lower_bounds1(opt.get(), 0.0) != NLOPT_SUCCESS ||
      nlopt_set_upper_bounds1(opt.get(), 1.0) != NLOPT_SUCCESS ||
      nlopt_set_min_objective(opt.get(), &SearchState::Callback, &state) != NLOPT_SUCCESS ||
      nlopt_set_maxeval(opt.get(), options.max_evaluations) != NLOPT_SUCCESS) {
    throw Error(kWhere, "NLopt rejected the DIRECT-L settings");
  }
  std::vector<double> x(d, 0.5);  // DIRECT ignores the start point; it must lie in the box
  double minimum = 0.0;
  const nlopt_result result = nlopt_optimize(opt.get(), x.data(), &minimum);
  opt.reset();
  if (state.pending()) std::rethrow_exception(state.pending());
  summary.termination = TerminationString(result);
  summary.total_time_s = SecondsSince(start);
  return summary;
}

}  // namespace anfis::trainer
