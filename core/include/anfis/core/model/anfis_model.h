// The host-side ANFIS model: a first-order Sugeno system (eqs. (10)-(15)) plus what it means.
//
// Storage is std::vector in exactly the layout of runtime/sugeno.h, so View() is a zero-copy
// runtime::SugenoView<double> and Evaluate() runs the one forward pass of runtime/. MF parameters
// and consequents are in the scaled input space z_i = (x_i - offset_i) / scale_i (sugeno.h).
//
// Two kinds of model:
//  - static: a plain map from named inputs (table columns) to a named output (`anfis fit` on a
//    table, an imported MATLAB .fis);
//  - observer: a dedicated observer (paper section V). Each input is a regressor, a rig signal
//    delayed by a lag in samples ({"h3_cm", 1} is h3[k-1]) or the observer's own previous
//    estimate ({kSelfSignal, 1}, a recurrent input); the output is the estimated signal
//    ("h2_cm"), produced every sample_time_s.
// Training provenance (tool version, data files, seed, options, RMSE) is a free-form JSON object.
//
// Validation names the first problem with the JSON pointer it has in the model file
// (docs/model-format.md), e.g. "/rules/3/mfs/1/sigma", so that messages about an in-memory model
// and about a file read the same way.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "anfis/runtime/membership.h"
#include "anfis/runtime/sugeno.h"

namespace anfis {

// The signal name of a recurrent input: the observer's own estimate.
inline constexpr char kSelfSignal[] = "self";

// Longest lag an observer input may have, in samples (a day at 1 s).
inline constexpr int kMaxObserverLag = 86400;

enum class ModelKind { kStatic, kObserver };

// One input MF in named form. Units are those of the scaled input z.
struct MembershipFunction {
  runtime::MembershipKind kind = runtime::MembershipKind::kGaussian;
  double centre = 0.0;  // c of eq. (11) (Gaussian) or of the bell
  double width = 1.0;   // sigma of eq. (11) (Gaussian) or the bell half-width a; > 0
  double shape = 0.0;   // bell slope b > 0; 0 for a Gaussian

  static MembershipFunction Gaussian(double c, double sigma);
  static MembershipFunction Bell(double a, double b, double c);
};

// What one input is. `signal` and `lag` are meaningful for observers only (empty / 0 otherwise).
struct ModelInput {
  std::string name;    // unique within the model: a column name or e.g. "h3_cm[k-1]"
  std::string signal;  // observer: rig signal ("h3_cm", "u1_pct") or kSelfSignal
  int lag = 0;         // observer: delay in samples, 0 ... kMaxObserverLag (>= 1 for self)
  // false: the input enters the consequents of eq. (14) only, not the premises. Its MFs are then
  // one MF shared by every rule (grid: a single MF; scatter: the same MF in every rule), so it
  // adds the same term to every rule's log strength and cancels in eq. (13): y is affine in it,
  // with the slope sum_r wbar_r p_{r,i} / scale_i. The trainer holds those MFs fixed.
  bool premise = true;
};

// The first problem found by validation: a JSON pointer into the model's file form and a message.
struct ModelProblem {
  std::string path;  // e.g. "/inputs/0/scale"
  std::string what;  // e.g. "must be > 0, found 0"
};

class AnfisModel {
 public:
  AnfisModel() = default;  // no inputs: not valid until built with Grid() or Scatter()

  // A grid partition (rules = product of mfs_per_input) or a scatter partition (num_rules rules,
  // each with its own MF on every input). MFs start as Gaussian(c = 0, sigma = 1), scaling as
  // the identity and consequents as 0; the kind is kStatic. Throws Error on empty sizes.
  static AnfisModel Grid(std::vector<ModelInput> inputs, const std::vector<size_t>& mfs_per_input);
  static AnfisModel Scatter(std::vector<ModelInput> inputs, size_t num_rules);

  // --- Structure.
  runtime::Partition partition() const { return partition_; }
  size_t num_inputs() const { return inputs_.size(); }
  size_t num_rules() const { return num_rules_; }
  size_t num_mfs() const { return mf_kinds_.size(); }
  // MFs on input i: the grid count, or num_rules() for scatter.
  size_t mf_count(size_t input) const { return mf_counts_.at(input); }
  // The MF (local to its input, 0 ... mf_count(input) - 1) that `rule` takes on `input`.
  size_t RuleMf(size_t rule, size_t input) const;
  // The index of MF j of `input` in the runtime layout (mf_kinds(), mf_params() / stride).
  size_t MfIndex(size_t input, size_t j) const;

  // --- Metadata.
  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  ModelKind kind() const { return kind_; }
  void set_kind(ModelKind kind) { kind_ = kind; }
  // Output signal of an observer ("h2_cm") or output column of a static model.
  const std::string& output() const { return output_; }
  void set_output(std::string output) { output_ = std::move(output); }
  // Observer sample time in s (> 0); 0 for a static model.
  double sample_time_s() const { return sample_time_s_; }
  void set_sample_time_s(double sample_time_s) { sample_time_s_ = sample_time_s; }
  const std::vector<ModelInput>& inputs() const { return inputs_; }
  ModelInput& mutable_input(size_t i) { return inputs_.at(i); }
  // Free-form training provenance; must be a JSON object with finite numbers.
  const nlohmann::json& provenance() const { return provenance_; }
  nlohmann::json& mutable_provenance() { return provenance_; }

  // --- Input scaling: z_i = (x_i - offset_i) / scale_i, offset in x units, scale > 0.
  double offset(size_t input) const { return offsets_.at(input); }
  double scale(size_t input) const { return scales_.at(input); }
  void set_scaling(size_t input, double offset, double scale);

  // --- MFs. `j` is local to the input (for scatter: the rule index).
  MembershipFunction mf(size_t input, size_t j) const;
  void set_mf(size_t input, size_t j, const MembershipFunction& mf);

  // --- Consequents of eq. (14): f_r = sum_i coefficient(r, i) z_i + constant(r).
  double coefficient(size_t rule, size_t input) const;
  double constant(size_t rule) const;
  void set_consequent(size_t rule, const std::vector<double>& coefficients, double constant);

  // --- Raw parameter arrays in the runtime layout (sugeno.h), for the trainer. Sizes are fixed
  // by the structure: num_mfs() * runtime::kMembershipParamStride and
  // num_rules() * (num_inputs() + 1).
  const std::vector<double>& mf_params() const { return mf_params_; }
  double* mutable_mf_params() { return mf_params_.data(); }
  const std::vector<double>& consequents() const { return consequents_; }
  double* mutable_consequents() { return consequents_.data(); }
  const std::vector<runtime::MembershipKind>& mf_kinds() const { return mf_kinds_; }

  // --- Evaluation with the runtime forward pass.
  // Points into this model's storage; valid while the model lives and is not assigned to.
  runtime::SugenoView<double> View() const;
  // y of eq. (15) for x in signal units (x.size() == num_inputs()). Throws Error when x has the
  // wrong size or a non-finite value, or the model is invalid.
  double Evaluate(const std::vector<double>& x) const;
  // wbar of eq. (13) for x, one per rule (same errors as Evaluate).
  std::vector<double> NormalizedFiringStrengths(const std::vector<double>& x) const;

  // --- Validation: sizes consistent, names present and unique, sigma / a / b > 0, scales > 0,
  // every number finite, observer fields sane. Problems are reported in file order.
  std::optional<ModelProblem> FindProblem() const;
  // Throws Error(where = path, what) for the first problem.
  void Validate() const;
  // False with "path: what" in *error for the first problem.
  bool IsValid(std::string* error) const;

 private:
  void InitStorage(std::vector<ModelInput> inputs, runtime::Partition partition,
                   std::vector<size_t> mf_counts, size_t num_rules);

  std::string name_;
  ModelKind kind_ = ModelKind::kStatic;
  std::string output_;
  double sample_time_s_ = 0.0;
  std::vector<ModelInput> inputs_;
  nlohmann::json provenance_ = nlohmann::json::object();

  runtime::Partition partition_ = runtime::Partition::kGrid;
  size_t num_rules_ = 0;
  std::vector<size_t> mf_counts_;  // per input
  std::vector<size_t> mf_bases_;   // first MF index of each input
  std::vector<runtime::MembershipKind> mf_kinds_;
  std::vector<double> mf_params_;
  std::vector<double> offsets_;
  std::vector<double> scales_;
  std::vector<double> consequents_;
};

}  // namespace anfis
