#include "anfis/core/model/anfis_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"

namespace anfis {

namespace {

using runtime::MembershipKind;
using runtime::Partition;

constexpr size_t kStride = runtime::kMembershipParamStride;

bool HasControlCharacter(const std::string& s) {
  for (char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  }
  return false;
}

// Collects the first problem; later checks are skipped once one is found.
class ProblemFinder {
 public:
  bool found() const { return problem_.has_value(); }
  std::optional<ModelProblem> Take() { return std::move(problem_); }

  void Report(const std::string& path, const std::string& what) {
    if (!problem_) problem_ = ModelProblem{path, what};
  }
  void Finite(const std::string& path, double v) {
    if (!std::isfinite(v)) Report(path, "must be finite, found " + FormatJsonNumber(v));
  }
  void Positive(const std::string& path, double v) {
    Finite(path, v);
    if (std::isfinite(v) && !(v > 0)) Report(path, "must be > 0, found " + FormatJsonNumber(v));
  }
  void Name(const std::string& path, const std::string& s) {
    if (s.empty()) Report(path, "must not be empty");
    if (HasControlCharacter(s)) Report(path, "must not contain control characters");
  }
  void Membership(const std::string& path, const double* p, MembershipKind kind) {
    switch (kind) {
      case MembershipKind::kGaussian:
        Finite(path + "/c", p[runtime::kMfCentre]);
        Positive(path + "/sigma", p[runtime::kMfWidth]);
        if (p[runtime::kMfShape] != 0.0) {
          Report(path, "a Gaussian has no shape parameter; its slot must be 0, found " +
                           FormatJsonNumber(p[runtime::kMfShape]));
        }
        return;
      case MembershipKind::kGeneralizedBell:
        Positive(path + "/a", p[runtime::kMfWidth]);
        Positive(path + "/b", p[runtime::kMfShape]);
        Finite(path + "/c", p[runtime::kMfCentre]);
        return;
    }
    Report(path + "/type", "unknown membership function kind");
  }
  // Free-form JSON: every number finite (NaN and Inf have no JSON form).
  void FiniteJson(const std::string& path, const nlohmann::json& v) {
    if (v.is_number_float()) {
      Finite(path, v.get<double>());
    } else if (v.is_object()) {
      for (auto it = v.begin(); it != v.end(); ++it)
        FiniteJson(path + "/" + JsonPointerToken(it.key()), *it);
    } else if (v.is_array()) {
      for (size_t i = 0; i < v.size(); ++i) FiniteJson(path + "/" + std::to_string(i), v[i]);
    }
  }

 private:
  std::optional<ModelProblem> problem_;
};

}  // namespace

MembershipFunction MembershipFunction::Gaussian(double c, double sigma) {
  return MembershipFunction{MembershipKind::kGaussian, c, sigma, 0.0};
}

MembershipFunction MembershipFunction::Bell(double a, double b, double c) {
  return MembershipFunction{MembershipKind::kGeneralizedBell, c, a, b};
}

AnfisModel AnfisModel::Grid(std::vector<ModelInput> inputs,
                            const std::vector<size_t>& mfs_per_input) {
  if (inputs.empty()) throw Error("AnfisModel::Grid", "a model needs at least one input");
  if (mfs_per_input.size() != inputs.size()) {
    throw Error("AnfisModel::Grid", "expected " + std::to_string(inputs.size()) +
                                        " MF counts, found " +
                                        std::to_string(mfs_per_input.size()));
  }
  if (inputs.size() > runtime::kMaxSugenoInputs) {
    throw Error("AnfisModel::Grid",
                "at most " + std::to_string(runtime::kMaxSugenoInputs) + " inputs");
  }
  const size_t rules = runtime::GridNumRules(mfs_per_input.data(), mfs_per_input.size());
  if (rules == 0) {
    throw Error("AnfisModel::Grid", "every input needs at least one MF (and the grid must fit)");
  }
  AnfisModel model;
  model.InitStorage(std::move(inputs), Partition::kGrid, mfs_per_input, rules);
  return model;
}

AnfisModel AnfisModel::Scatter(std::vector<ModelInput> inputs, size_t num_rules) {
  if (inputs.empty()) throw Error("AnfisModel::Scatter", "a model needs at least one input");
  if (inputs.size() > runtime::kMaxSugenoInputs) {
    throw Error("AnfisModel::Scatter",
                "at most " + std::to_string(runtime::kMaxSugenoInputs) + " inputs");
  }
  if (num_rules == 0) throw Error("AnfisModel::Scatter", "a model needs at least one rule");
  AnfisModel model;
  const size_t n = inputs.size();
  model.InitStorage(std::move(inputs), Partition::kScatter, std::vector<size_t>(n, num_rules),
                    num_rules);
  return model;
}

void AnfisModel::InitStorage(std::vector<ModelInput> inputs, Partition partition,
                             std::vector<size_t> mf_counts, size_t num_rules) {
  inputs_ = std::move(inputs);
  partition_ = partition;
  num_rules_ = num_rules;
  mf_counts_ = std::move(mf_counts);
  mf_bases_.assign(mf_counts_.size(), 0);
  size_t total = 0;
  for (size_t i = 0; i < mf_counts_.size(); ++i) {
    mf_bases_[i] = total;
    total += mf_counts_[i];
  }
  mf_kinds_.assign(total, MembershipKind::kGaussian);
  mf_params_.assign(total * kStride, 0.0);
  for (size_t k = 0; k < total; ++k) mf_params_[k * kStride + runtime::kMfWidth] = 1.0;
  offsets_.assign(inputs_.size(), 0.0);
  scales_.assign(inputs_.size(), 1.0);
  consequents_.assign(num_rules * runtime::SugenoConsequentStride(inputs_.size()), 0.0);
}

size_t AnfisModel::MfIndex(size_t input, size_t j) const {
  ANFIS_CHECK(input < num_inputs()) << "input " << input << " of " << num_inputs();
  ANFIS_CHECK(j < mf_counts_[input]) << "MF " << j << " of " << mf_counts_[input];
  return mf_bases_[input] + j;
}

size_t AnfisModel::RuleMf(size_t rule, size_t input) const {
  ANFIS_CHECK(rule < num_rules_) << "rule " << rule << " of " << num_rules_;
  ANFIS_CHECK(input < num_inputs()) << "input " << input << " of " << num_inputs();
  if (partition_ == Partition::kScatter) return rule;
  return runtime::GridRuleMf(mf_counts_.data(), mf_counts_.size(), rule, input);
}

void AnfisModel::set_scaling(size_t input, double offset, double scale) {
  offsets_.at(input) = offset;
  scales_.at(input) = scale;
}

MembershipFunction AnfisModel::mf(size_t input, size_t j) const {
  const size_t k = MfIndex(input, j);
  const double* p = &mf_params_[k * kStride];
  return MembershipFunction{mf_kinds_[k], p[runtime::kMfCentre], p[runtime::kMfWidth],
                            p[runtime::kMfShape]};
}

void AnfisModel::set_mf(size_t input, size_t j, const MembershipFunction& mf) {
  const size_t k = MfIndex(input, j);
  mf_kinds_[k] = mf.kind;
  double* p = &mf_params_[k * kStride];
  p[runtime::kMfCentre] = mf.centre;
  p[runtime::kMfWidth] = mf.width;
  p[runtime::kMfShape] = mf.kind == MembershipKind::kGaussian ? 0.0 : mf.shape;
}

double AnfisModel::coefficient(size_t rule, size_t input) const {
  ANFIS_CHECK(rule < num_rules_ && input < num_inputs()) << "rule " << rule << ", input " << input;
  return consequents_[rule * runtime::SugenoConsequentStride(num_inputs()) + input];
}

double AnfisModel::constant(size_t rule) const {
  ANFIS_CHECK(rule < num_rules_) << "rule " << rule << " of " << num_rules_;
  const size_t stride = runtime::SugenoConsequentStride(num_inputs());
  return consequents_[rule * stride + num_inputs()];
}

void AnfisModel::set_consequent(size_t rule, const std::vector<double>& coefficients,
                                double constant) {
  ANFIS_CHECK(rule < num_rules_) << "rule " << rule << " of " << num_rules_;
  ANFIS_CHECK(coefficients.size() == num_inputs())
      << coefficients.size() << " coefficients for " << num_inputs() << " inputs";
  double* row = &consequents_[rule * runtime::SugenoConsequentStride(num_inputs())];
  for (size_t i = 0; i < coefficients.size(); ++i) row[i] = coefficients[i];
  row[num_inputs()] = constant;
}

runtime::SugenoView<double> AnfisModel::View() const {
  return runtime::SugenoView<double>{partition_,        inputs_.size(),   num_rules_,
                                     mf_counts_.data(), mf_kinds_.data(), mf_params_.data(),
                                     offsets_.data(),   scales_.data(),   consequents_.data()};
}

namespace {

// Runs the forward pass and turns a status into an Error.
void RunForward(const AnfisModel& model, const std::vector<double>& x,
                std::vector<double>* workspace, double* y) {
  const std::string where = model.name().empty() ? std::string("model") : model.name();
  if (x.size() != model.num_inputs()) {
    throw Error(where, "expected " + std::to_string(model.num_inputs()) + " inputs, found " +
                           std::to_string(x.size()));
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw Error(where, "input " + std::to_string(i) + " (" + model.inputs()[i].name +
                             ") is not finite: " + FormatJsonNumber(x[i]));
    }
  }
  const runtime::SugenoView<double> view = model.View();
  workspace->assign(runtime::SugenoWorkspaceSize(view.num_inputs, model.num_mfs(), view.num_rules),
                    0.0);
  const runtime::SugenoStatus status =
      y != nullptr ? runtime::SugenoEvaluate(view, x.data(), workspace->data(), y)
                   : runtime::SugenoFiringStrengths(view, x.data(), workspace->data());
  if (status == runtime::SugenoStatus::kOk) return;
  if (status == runtime::SugenoStatus::kInvalidModel) model.Validate();
  throw Error(where, std::string("forward pass failed: ") + runtime::SugenoStatusString(status));
}

}  // namespace

double AnfisModel::Evaluate(const std::vector<double>& x) const {
  std::vector<double> workspace;
  double y = 0.0;
  RunForward(*this, x, &workspace, &y);
  return y;
}

std::vector<double> AnfisModel::NormalizedFiringStrengths(const std::vector<double>& x) const {
  std::vector<double> workspace;
  RunForward(*this, x, &workspace, nullptr);
  const double* wbar = runtime::SugenoNormalizedFiringStrengths(View(), workspace.data());
  return std::vector<double>(wbar, wbar + num_rules_);
}

std::optional<ModelProblem> AnfisModel::FindProblem() const {
  ProblemFinder f;
  const bool observer = kind_ == ModelKind::kObserver;
  f.Name("/name", name_);
  if (kind_ != ModelKind::kStatic && !observer) f.Report("/kind", "unknown model kind");
  f.Name("/output", output_);
  if (observer && output_ == kSelfSignal) {
    f.Report("/output",
             std::string("\"") + kSelfSignal + "\" names recurrent inputs, not an output");
  }
  if (observer) {
    f.Positive("/sample_time_s", sample_time_s_);
  } else if (sample_time_s_ != 0.0) {
    f.Report("/sample_time_s", "a static model has no sample time; must be 0, found " +
                                   FormatJsonNumber(sample_time_s_));
  }
  if (partition_ != Partition::kGrid && partition_ != Partition::kScatter) {
    f.Report("/partition", "unknown partition");
  }
  const size_t n = inputs_.size();
  if (n == 0) f.Report("/inputs", "a model needs at least one input");
  if (n > runtime::kMaxSugenoInputs) {
    f.Report("/inputs", "at most " + std::to_string(runtime::kMaxSugenoInputs) + " inputs, found " +
                            std::to_string(n));
  }
  // Storage sizes can only disagree if a caller broke the structure; say so plainly.
  const bool sizes_ok = mf_counts_.size() == n && mf_bases_.size() == n && offsets_.size() == n &&
                        scales_.size() == n && mf_params_.size() == mf_kinds_.size() * kStride &&
                        consequents_.size() == num_rules_ * runtime::SugenoConsequentStride(n) &&
                        num_rules_ > 0;
  if (!f.found() && !sizes_ok) f.Report("", "inconsistent model storage sizes");
  if (!f.found() && runtime::CheckSugenoStructure(View()) != runtime::SugenoStatus::kOk) {
    f.Report("/rules", "rule count does not match the MFs per input");
  }
  if (f.found()) return f.Take();

  std::map<std::string, size_t> names;
  std::map<std::pair<std::string, int>, size_t> regressors;
  for (size_t i = 0; i < n && !f.found(); ++i) {
    const ModelInput& in = inputs_[i];
    const std::string path = "/inputs/" + std::to_string(i);
    f.Name(path + "/name", in.name);
    const auto [name_it, name_new] = names.emplace(in.name, i);
    if (!name_new) {
      f.Report(path + "/name", "duplicate input name \"" + in.name + "\" (also /inputs/" +
                                   std::to_string(name_it->second) + "/name)");
    }
    if (observer) {
      f.Name(path + "/signal", in.signal);
      const int min_lag = in.signal == kSelfSignal ? 1 : 0;
      if (in.lag < min_lag || in.lag > kMaxObserverLag) {
        f.Report(path + "/lag", std::to_string(in.lag) + " is outside [" + std::to_string(min_lag) +
                                    ", " + std::to_string(kMaxObserverLag) + "]" +
                                    (min_lag == 1 ? " (a recurrent input needs lag >= 1)" : ""));
      }
      const auto [reg_it, reg_new] = regressors.emplace(std::make_pair(in.signal, in.lag), i);
      if (!reg_new) {
        f.Report(path, "duplicate regressor " + in.signal + " lag " + std::to_string(in.lag) +
                           " (also /inputs/" + std::to_string(reg_it->second) + ")");
      }
    } else {
      if (!in.signal.empty()) f.Report(path + "/signal", "a static model's inputs have no signal");
      if (in.lag != 0) f.Report(path + "/lag", "a static model's inputs have no lag");
    }
    f.Finite(path + "/offset", offsets_[i]);
    f.Positive(path + "/scale", scales_[i]);
    if (partition_ == Partition::kGrid) {
      for (size_t j = 0; j < mf_counts_[i]; ++j) {
        const size_t k = mf_bases_[i] + j;
        f.Membership(path + "/mfs/" + std::to_string(j), &mf_params_[k * kStride], mf_kinds_[k]);
      }
      if (!in.premise && mf_counts_[i] != 1) {
        f.Report(path + "/premise", "an input outside the premises has one MF, found " +
                                        std::to_string(mf_counts_[i]));
      }
    } else if (!in.premise) {
      const size_t k0 = mf_bases_[i];
      for (size_t r = 1; r < num_rules_ && !f.found(); ++r) {
        const size_t k = k0 + r;
        if (mf_kinds_[k] != mf_kinds_[k0] ||
            !std::equal(&mf_params_[k * kStride], &mf_params_[(k + 1) * kStride],
                        &mf_params_[k0 * kStride])) {
          f.Report(path + "/premise",
                   "an input outside the premises has the same MF in every "
                   "rule; rule " +
                       std::to_string(r) + "'s differs from rule 0's");
        }
      }
    }
  }
  const size_t stride = runtime::SugenoConsequentStride(n);
  for (size_t r = 0; r < num_rules_ && !f.found(); ++r) {
    const std::string path = "/rules/" + std::to_string(r);
    if (partition_ == Partition::kScatter) {
      for (size_t i = 0; i < n; ++i) {
        const size_t k = mf_bases_[i] + r;
        f.Membership(path + "/mfs/" + std::to_string(i), &mf_params_[k * kStride], mf_kinds_[k]);
      }
    }
    for (size_t i = 0; i < n; ++i) {
      f.Finite(path + "/coefficients/" + std::to_string(i), consequents_[r * stride + i]);
    }
    f.Finite(path + "/constant", consequents_[r * stride + n]);
  }
  if (!f.found()) {
    if (!provenance_.is_object()) {
      f.Report("/provenance", std::string("must be an object, found ") + provenance_.type_name());
    } else {
      f.FiniteJson("/provenance", provenance_);
    }
  }
  return f.Take();
}

void AnfisModel::Validate() const {
  if (auto problem = FindProblem()) throw Error(problem->path, problem->what);
}

bool AnfisModel::IsValid(std::string* error) const {
  const auto problem = FindProblem();
  if (!problem) return true;
  if (error != nullptr) *error = problem->path + ": " + problem->what;
  return false;
}

}  // namespace anfis
