// Premise derivatives (analytic, runtime/sugeno_gradient.h, or by automatic differentiation
// through the shared forward pass) and the two premise optimizers (Ceres Levenberg-Marquardt,
// Jang's normalised gradient descent).
//
// Ceres sees one residual block holding every sample (or the premise_max_samples subset) and one
// parameter block holding every premise parameter (then every consequent in joint mode). The
// cost function is a hand-written ceres::CostFunction so that it can split the rows over threads
// itself. kAnalytic: one SugenoEvaluateWithGradient per sample gives the whole row. kAutodiff:
// what DynamicAutoDiffCostFunction does (jets of kJetStride derivatives, one forward pass per
// stride); the consequent columns are the exact regressor rows. The cost function
// evaluates rows in fixed blocks on our own threads. Ceres itself runs with one thread: its
// multi-threaded evaluator sums per-thread costs in an order that depends on scheduling, which
// would make the trust-region updates, and so the model, differ in the last bits between runs.
#include "anfis/trainer/premise.h"

#include <ceres/ceres.h>
#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include "anfis/core/util/error.h"
#include "anfis/runtime/sugeno_gradient.h"
#include "parallel.h"

namespace anfis::trainer {
namespace {

using runtime::MembershipKind;
using runtime::SugenoStatus;

constexpr int kJetStride = 8;  // derivatives carried per forward pass
using Jet = ceres::Jet<double, kJetStride>;

// Positions in model.mf_params() of the premise vector entries.
// Premise slots followed by every consequent, encoded as mf_params().size() + index: the joint
// parameter vector of TrainOptions::ceres_joint_consequents.
std::vector<size_t> JointSlots(const AnfisModel& model) {
  std::vector<size_t> slots = PremiseSlots(model);
  for (size_t k = 0; k < model.consequents().size(); ++k)
    slots.push_back(model.mf_params().size() + k);
  return slots;
}

// One thread's jet copy of a model: every array of the view as jets, premise entries seeded
// kJetStride at a time.
class JetModel {
 public:
  JetModel(const AnfisModel& model, const std::vector<size_t>& slots)
      : slots_(slots),
        mf_(Jets(model.mf_params())),
        consequents_(Jets(model.consequents())),
        num_params_(slots.size()) {
    const runtime::SugenoView<double> v = model.View();
    for (size_t i = 0; i < v.num_inputs; ++i) {
      offsets_.emplace_back(v.input_offsets[i]);
      scales_.emplace_back(v.input_scales[i]);
    }
    x_.resize(v.num_inputs);
    workspace_.resize(
        runtime::SugenoWorkspaceSize(v.num_inputs, runtime::SugenoNumMfs(v), v.num_rules));
    view_ = runtime::SugenoView<Jet>{v.partition,     v.num_inputs,   v.num_rules,
                                     v.mf_counts,     v.mf_kinds,     mf_.data(),
                                     offsets_.data(), scales_.data(), consequents_.data()};
  }

  size_t num_groups() const { return (num_params_ + kJetStride - 1) / kJetStride; }

  // Derivative slot d of the jets is d/d premise[group * kJetStride + d].
  void Seed(size_t group) {
    for (Jet& j : mf_) j.v.setZero();
    for (Jet& j : consequents_) j.v.setZero();
    for (size_t d = 0; d < static_cast<size_t>(kJetStride); ++d) {
      const size_t p = group * kJetStride + d;
      if (p >= num_params_) break;
      Jet& target = slots_[p] < mf_.size() ? mf_[slots_[p]] : consequents_[slots_[p] - mf_.size()];
      target.v[static_cast<Eigen::Index>(d)] = 1.0;
    }
  }

  SugenoStatus Evaluate(const double* x, Jet* y) {
    for (size_t i = 0; i < x_.size(); ++i) x_[i] = Jet(x[i]);
    return runtime::SugenoEvaluate(view_, x_.data(), workspace_.data(), y);
  }

 private:
  static std::vector<Jet> Jets(const std::vector<double>& values) {
    return std::vector<Jet>(values.begin(), values.end());
  }

  const std::vector<size_t>& slots_;
  std::vector<Jet> mf_, consequents_, offsets_, scales_, x_, workspace_;
  size_t num_params_;
  runtime::SugenoView<Jet> view_{};
};

// The samples a step works on: all rows, or an evenly strided subset.
struct SampleSet {
  const Dataset* data = nullptr;
  std::vector<size_t> rows;  // empty: all rows

  size_t size() const { return rows.empty() ? data->num_samples() : rows.size(); }
  Eigen::Index row(size_t k) const { return static_cast<Eigen::Index>(rows.empty() ? k : rows[k]); }
};

// EvaluateBlock's kAnalytic Jacobian: one SugenoEvaluateWithGradient per sample gives dy / d
// mf_params and dy / d consequents, from which the row picks the slots.
bool EvaluateBlockAnalytic(const AnfisModel& model, const std::vector<size_t>& slots,
                           const SampleSet& set, size_t begin, size_t count, double* res,
                           double* jac) {
  const Dataset& data = *set.data;
  const runtime::SugenoView<double> view = model.View();
  std::vector<double> workspace(runtime::SugenoGradientWorkspaceSize(
      view.num_inputs, runtime::SugenoNumMfs(view), view.num_rules));
  std::vector<double> premise(model.mf_params().size());
  std::vector<double> consequent(model.consequents().size());
  const size_t p = slots.size();
  const size_t mf_size = premise.size();
  const bool joint =
      std::any_of(slots.begin(), slots.end(), [&](size_t s) { return s >= mf_size; });
  for (size_t k = 0; k < count; ++k) {
    const Eigen::Index row = set.row(begin + k);
    double y = 0.0;
    if (runtime::SugenoEvaluateWithGradient(view, data.x.row(row).data(), workspace.data(), &y,
                                            premise.data(), joint ? consequent.data() : nullptr) !=
        SugenoStatus::kOk) {
      return false;
    }
    res[k] = y - data.y(row);
    double* out = jac + k * p;
    for (size_t q = 0; q < p; ++q) {
      out[q] = slots[q] < mf_size ? premise[slots[q]] : consequent[slots[q] - mf_size];
    }
  }
  return true;
}

// Residuals y_hat - y of samples [begin, begin + count) of `set` into res, and when jac is not
// null their Jacobian rows (count x P, row-major) by `method`. False when the forward pass fails.
bool EvaluateBlock(const AnfisModel& model, const std::vector<size_t>& slots, const SampleSet& set,
                   size_t begin, size_t count, PremiseJacobian method, double* res, double* jac) {
  const Dataset& data = *set.data;
  if (jac != nullptr && method == PremiseJacobian::kAnalytic) {
    return EvaluateBlockAnalytic(model, slots, set, begin, count, res, jac);
  }
  if (jac == nullptr) {
    const runtime::SugenoView<double> view = model.View();
    std::vector<double> workspace(
        runtime::SugenoWorkspaceSize(view.num_inputs, runtime::SugenoNumMfs(view), view.num_rules));
    for (size_t k = 0; k < count; ++k) {
      const Eigen::Index row = set.row(begin + k);
      double y = 0.0;
      if (runtime::SugenoEvaluate(view, data.x.row(row).data(), workspace.data(), &y) !=
          SugenoStatus::kOk) {
        return false;
      }
      res[k] = y - data.y(row);
    }
    return true;
  }
  const size_t p = slots.size();
  const size_t mf_size = model.mf_params().size();
  // Consequent slots (joint mode) follow the premise slots; y is linear in them, so their
  // Jacobian columns are exactly the regressor row of eqs. (14)-(15).
  const size_t num_premise = static_cast<size_t>(
      std::find_if(slots.begin(), slots.end(), [&](size_t s) { return s >= mf_size; }) -
      slots.begin());
  if (num_premise < p) {
    const runtime::SugenoView<double> view = model.View();
    std::vector<double> workspace(
        runtime::SugenoWorkspaceSize(view.num_inputs, runtime::SugenoNumMfs(view), view.num_rules));
    std::vector<double> row(model.consequents().size());
    for (size_t k = 0; k < count; ++k) {
      if (runtime::SugenoFiringStrengths(view, data.x.row(set.row(begin + k)).data(),
                                         workspace.data()) != SugenoStatus::kOk) {
        return false;
      }
      runtime::SugenoConsequentRegressor(view, workspace.data(), row.data());
      double* out = jac + k * p;
      for (size_t q = num_premise; q < p; ++q) out[q] = row[slots[q] - mf_size];
    }
  }
  const std::vector<size_t> premise_slots(slots.begin(),
                                          slots.begin() + static_cast<std::ptrdiff_t>(num_premise));
  JetModel jets(model, premise_slots);
  for (size_t g = 0; g < jets.num_groups(); ++g) {
    jets.Seed(g);
    const size_t first = g * kJetStride;
    const size_t width = std::min<size_t>(kJetStride, num_premise - first);
    for (size_t k = 0; k < count; ++k) {
      const Eigen::Index row = set.row(begin + k);
      Jet y;
      if (jets.Evaluate(data.x.row(row).data(), &y) != SugenoStatus::kOk) return false;
      if (g == 0) res[k] = y.a - data.y(row);
      double* out = jac + k * p + first;
      for (size_t d = 0; d < width; ++d) out[d] = y.v[static_cast<Eigen::Index>(d)];
    }
  }
  return true;
}

// Residuals (and Jacobian) of the whole set, block-parallel; each block writes its own rows.
bool EvaluateAll(const AnfisModel& model, const std::vector<size_t>& slots, const SampleSet& set,
                 int num_threads, size_t block_rows, PremiseJacobian method, double* res,
                 double* jac) {
  const RowBlocks blocks{set.size(), block_rows};
  std::vector<char> ok(blocks.num_blocks(), 0);
  const size_t p = slots.size();
  internal::ParallelFor(blocks.num_blocks(), num_threads, [&](size_t b) {
    const size_t begin = blocks.begin(b);
    ok[b] = EvaluateBlock(model, slots, set, begin, blocks.size(b), method, res + begin,
                          jac == nullptr ? nullptr : jac + begin * p)
                ? 1
                : 0;
  });
  return std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; });
}

class PremiseCost final : public ceres::CostFunction {
 public:
  PremiseCost(const AnfisModel& model, std::vector<size_t> slots, SampleSet set, int num_threads,
              size_t block_rows, PremiseJacobian method)
      : model_(model),
        slots_(std::move(slots)),
        set_(std::move(set)),
        num_threads_(num_threads),
        block_rows_(block_rows),
        method_(method) {
    set_num_residuals(static_cast<int>(set_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int32_t>(slots_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    // Ceres calls this from one thread (Solver::Options::num_threads = 1).
    double* mf = model_.mutable_mf_params();
    double* consequents = model_.mutable_consequents();
    const size_t mf_size = model_.mf_params().size();
    for (size_t p = 0; p < slots_.size(); ++p) {
      if (slots_[p] < mf_size) {
        mf[slots_[p]] = parameters[0][p];
      } else {
        consequents[slots_[p] - mf_size] = parameters[0][p];
      }
    }
    return EvaluateAll(model_, slots_, set_, num_threads_, block_rows_, method_, residuals,
                       jacobians == nullptr ? nullptr : jacobians[0]);
  }

 private:
  mutable AnfisModel model_;
  std::vector<size_t> slots_;
  SampleSet set_;
  int num_threads_;
  size_t block_rows_;
  PremiseJacobian method_;
};

double HalfSumSquares(const std::vector<double>& r) {
  double s = 0.0;
  for (double v : r) s += v * v;
  return 0.5 * s;
}

}  // namespace

std::vector<size_t> PremiseSlots(const AnfisModel& model) {
  std::vector<size_t> slots;
  for (size_t i = 0; i < model.num_inputs(); ++i) {
    if (!model.inputs()[i].premise) continue;  // its shared MF stays as it is
    for (size_t j = 0; j < model.mf_count(i); ++j) {
      const size_t k = model.MfIndex(i, j);
      slots.push_back(k * runtime::kMembershipParamStride + runtime::kMfCentre);
      slots.push_back(k * runtime::kMembershipParamStride + runtime::kMfWidth);
      if (model.mf_kinds()[k] == MembershipKind::kGeneralizedBell) {
        slots.push_back(k * runtime::kMembershipParamStride + runtime::kMfShape);
      }
    }
  }
  return slots;  // ascending: input i's MFs are MfIndex(i, 0) ... in both partitions
}

std::vector<double> GetPremiseParameters(const AnfisModel& model) {
  std::vector<double> premise;
  for (size_t slot : PremiseSlots(model)) premise.push_back(model.mf_params()[slot]);
  return premise;
}

void SetPremiseParameters(const std::vector<double>& premise, AnfisModel* model) {
  const std::vector<size_t> slots = PremiseSlots(*model);
  ANFIS_CHECK(premise.size() == slots.size())
      << "premise vector has " << premise.size() << " entries, the model " << slots.size();
  double* mf = model->mutable_mf_params();
  for (size_t p = 0; p < slots.size(); ++p) mf[slots[p]] = premise[p];
}

std::vector<double> PremiseLowerBounds(const AnfisModel& model, double min_width,
                                       double min_bell_shape) {
  std::vector<double> lower;
  for (size_t slot : PremiseSlots(model)) {
    const size_t s = slot % runtime::kMembershipParamStride;
    lower.push_back(s == runtime::kMfCentre  ? -std::numeric_limits<double>::infinity()
                    : s == runtime::kMfWidth ? min_width
                                             : min_bell_shape);
  }
  return lower;
}

void EvaluatePremiseJacobian(const AnfisModel& model, const Dataset& data, PremiseJacobian method,
                             int num_threads, size_t block_rows, Eigen::VectorXd* residuals,
                             RowMatrix* jacobian) {
  const std::vector<size_t> slots = PremiseSlots(model);
  const SampleSet set{&data, {}};
  residuals->resize(static_cast<Eigen::Index>(set.size()));
  jacobian->resize(static_cast<Eigen::Index>(set.size()), static_cast<Eigen::Index>(slots.size()));
  if (!EvaluateAll(model, slots, set, num_threads, std::max<size_t>(block_rows, 1), method,
                   residuals->data(), jacobian->data())) {
    throw Error("premise Jacobian", "the forward pass failed on a sample");
  }
}

std::vector<double> PremiseLossGradient(const AnfisModel& model, const Dataset& data,
                                        int num_threads, size_t block_rows, double* loss,
                                        PremiseJacobian method) {
  const std::vector<size_t> slots = PremiseSlots(model);
  const size_t p = slots.size();
  SampleSet set{&data, {}};
  const RowBlocks blocks{set.size(), std::max<size_t>(block_rows, 1)};
  std::vector<Eigen::VectorXd> partial(blocks.num_blocks());
  std::vector<double> partial_loss(blocks.num_blocks(), 0.0);
  std::vector<char> ok(blocks.num_blocks(), 0);
  internal::ParallelFor(blocks.num_blocks(), num_threads, [&](size_t b) {
    const size_t m = blocks.size(b);
    Eigen::VectorXd r(static_cast<Eigen::Index>(m));
    RowMatrix j(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(p));
    ok[b] =
        EvaluateBlock(model, slots, set, blocks.begin(b), m, method, r.data(), j.data()) ? 1 : 0;
    partial[b] = j.transpose() * r;
    partial_loss[b] = 0.5 * r.squaredNorm();
  });
  if (!std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; })) {
    throw Error("premise gradient", "the forward pass failed on a sample");
  }
  Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p));
  double l = 0.0;
  for (size_t b = 0; b < partial.size(); ++b) {
    g += partial[b];
    l += partial_loss[b];
  }
  if (loss != nullptr) *loss = l;
  return std::vector<double>(g.data(), g.data() + g.size());
}

PremiseStepSummary CeresPremiseStep(const Dataset& data, const TrainOptions& options,
                                    AnfisModel* model, double* trust_region_radius) {
  PremiseStepSummary summary;
  SampleSet set{&data, {}};
  const size_t n = data.num_samples();
  if (options.premise_max_samples > 0 && n > options.premise_max_samples) {
    for (size_t k = 0; k < options.premise_max_samples; ++k) {
      set.rows.push_back(static_cast<size_t>((static_cast<unsigned long long>(k) * n) /
                                             options.premise_max_samples));
    }
  }
  const bool joint = options.ceres_joint_consequents;
  std::vector<double> theta = GetPremiseParameters(*model);
  std::vector<double> lower = PremiseLowerBounds(*model, options.min_width, options.min_bell_shape);
  for (size_t p = 0; p < theta.size(); ++p) theta[p] = std::max(theta[p], lower[p]);
  const size_t num_premise = theta.size();
  if (joint) {
    theta.insert(theta.end(), model->consequents().begin(), model->consequents().end());
    lower.resize(theta.size(), -std::numeric_limits<double>::infinity());
  }
  const std::vector<double> start = theta;

  ceres::Problem problem;
  problem.AddResidualBlock(
      new PremiseCost(*model, joint ? JointSlots(*model) : PremiseSlots(*model), set,
                      options.num_threads, options.block_rows, options.premise_jacobian),
      nullptr, theta.data());
  for (size_t p = 0; p < theta.size(); ++p) {
    if (std::isfinite(lower[p])) {
      problem.SetParameterLowerBound(theta.data(), static_cast<int>(p), lower[p]);
    }
  }
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.ceres_iterations_per_step;
  solver.function_tolerance = options.ceres_function_tolerance;
  solver.initial_trust_region_radius = trust_region_radius != nullptr && *trust_region_radius > 0.0
                                           ? *trust_region_radius
                                           : options.ceres_initial_trust_region;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary result;
  ceres::Solve(solver, &problem, &result);

  summary.iterations = std::max(0, static_cast<int>(result.iterations.size()) - 1);
  summary.initial_loss = result.initial_cost;
  summary.final_loss = result.final_cost;
  summary.message = result.message;
  if (!result.IsSolutionUsable() ||
      !std::all_of(theta.begin(), theta.end(), [](double v) { return std::isfinite(v); })) {
    summary.success = false;
    summary.message = "Ceres: " + result.message;
    return summary;
  }
  summary.success = true;
  summary.changed = theta != start;
  if (trust_region_radius != nullptr && !result.iterations.empty()) {
    *trust_region_radius = result.iterations.back().trust_region_radius;
  }
  SetPremiseParameters(
      std::vector<double>(theta.begin(), theta.begin() + static_cast<std::ptrdiff_t>(num_premise)),
      model);
  if (joint)
    std::copy(theta.begin() + static_cast<std::ptrdiff_t>(num_premise), theta.end(),
              model->mutable_consequents());
  return summary;
}

PremiseStepSummary JangPremiseStep(const Dataset& data, double step, const TrainOptions& options,
                                   AnfisModel* model) {
  PremiseStepSummary summary;
  double loss = 0.0;
  std::vector<double> g;
  try {
    g = PremiseLossGradient(*model, data, options.num_threads, options.block_rows, &loss,
                            options.premise_jacobian);
  } catch (const Error& e) {
    summary.message = e.what_only();
    return summary;
  }
  summary.initial_loss = loss;
  double norm2 = 0.0;
  for (double v : g) norm2 += v * v;
  const double norm = std::sqrt(norm2);
  summary.iterations = 1;
  if (!std::isfinite(norm)) {
    summary.message = "the premise gradient is not finite";
    return summary;
  }
  summary.success = true;
  if (norm == 0.0) {
    summary.message = "zero gradient";
    summary.final_loss = loss;
    return summary;
  }
  std::vector<double> theta = GetPremiseParameters(*model);
  const std::vector<double> start = theta;
  const std::vector<double> lower =
      PremiseLowerBounds(*model, options.min_width, options.min_bell_shape);
  for (size_t p = 0; p < theta.size(); ++p) {
    theta[p] = std::max(theta[p] - step * g[p] / norm, lower[p]);
  }
  summary.changed = theta != start;
  SetPremiseParameters(theta, model);
  std::vector<double> r(data.num_samples());
  const std::vector<size_t> slots = PremiseSlots(*model);
  SampleSet set{&data, {}};
  summary.final_loss = EvaluateAll(*model, slots, set, options.num_threads, options.block_rows,
                                   options.premise_jacobian, r.data(), nullptr)
                           ? HalfSumSquares(r)
                           : std::numeric_limits<double>::infinity();
  return summary;
}

}  // namespace anfis::trainer
