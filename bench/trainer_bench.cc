// Trainer speed and accuracy (trainer/): Jang's Mackey-Glass set-up (2 MFs per input, 16 rules)
// with Gaussian and bell MFs, the Ceres and Jang premise steps; and one hybrid iteration on
// N = 10^3 ... 10^6 samples with 20 rules and 4 inputs. Run from the repository root (the data
// are read from data/benchmarks/mackey-glass/). Counters: train / check RMSE, iterations,
// peak resident memory (MB, process-wide maximum so far). BM_PremiseJacobian: samples/s of the
// premise Jacobian, analytic against autodiff.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <fstream>
#include <string>
#include <vector>

#include "anfis/core/util/random.h"
#include "anfis/trainer/hybrid_trainer.h"
#include "anfis/trainer/initialization.h"
#include "anfis/trainer/least_squares.h"
#include "anfis/trainer/premise.h"

namespace {

using anfis::AnfisModel;
using anfis::MembershipFunction;
using anfis::trainer::Dataset;
using anfis::trainer::GridOptions;
using anfis::trainer::PremiseOptimizer;
using anfis::trainer::TrainHybrid;
using anfis::trainer::TrainOptions;
using anfis::trainer::TrainSummary;
using MembershipKind = anfis::runtime::MembershipKind;

bool ReadSet(const std::string& path, Dataset* out) {
  std::ifstream in(path);
  std::vector<double> v;
  double x = 0.0;
  while (in >> x) v.push_back(x);
  if (v.empty() || v.size() % 5 != 0) return false;
  Eigen::MatrixXd t(static_cast<Eigen::Index>(v.size() / 5), 5);
  for (Eigen::Index r = 0; r < t.rows(); ++r) {
    for (Eigen::Index c = 0; c < 5; ++c) t(r, c) = v[static_cast<size_t>(r * 5 + c)];
  }
  *out = Dataset::FromTable(t);
  return true;
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

struct MackeyGlass {
  Dataset train, check;
  bool ok = false;
  MackeyGlass() {
    const std::string dir = "data/benchmarks/mackey-glass/";
    ok = ReadSet(dir + "jang-example4-data.trn", &train) &&
         ReadSet(dir + "jang-example4-data.chk", &check);
  }
};
const MackeyGlass& Data() {
  static const MackeyGlass data;
  return data;
}

MembershipKind KindOf(int64_t arg) {
  return arg == 0 ? MembershipKind::kGaussian : MembershipKind::kGeneralizedBell;
}

// Full training: args {mf kind (0 Gaussian, 1 bell), optimizer (0 Ceres, 1 Jang), iterations,
// target check RMSE x 1e6 (0: none), Ceres joint consequents (1) or frozen (0)}. Time per iteration
// = real time / counter "iterations".
void BM_MackeyGlassTrain(benchmark::State& state) {
  const MackeyGlass& mg = Data();
  if (!mg.ok) {
    state.SkipWithError("data/benchmarks/mackey-glass/ not found (run from the repo root)");
    return;
  }
  GridOptions grid;
  grid.mfs_per_input = {2};
  grid.mf_kind = KindOf(state.range(0));
  TrainOptions options;
  options.optimizer = state.range(1) == 0 ? PremiseOptimizer::kCeres : PremiseOptimizer::kJang;
  options.max_iterations = static_cast<int>(state.range(2));
  options.patience = options.max_iterations + 1;
  options.target_rmse = static_cast<double>(state.range(3)) * 1e-6;
  options.ceres_joint_consequents = state.range(4) != 0;
  TrainSummary summary;
  for (auto _ : state) {
    AnfisModel model = anfis::trainer::InitGrid(mg.train, grid);
    summary = TrainHybrid(mg.train, &mg.check, options, &model);
    benchmark::DoNotOptimize(model.consequents().data());
  }
  state.counters["train_rmse"] = summary.best_train_rmse;
  state.counters["check_rmse"] = summary.best_check_rmse;
  state.counters["iterations"] =
      summary.iterations.empty() ? 0 : summary.iterations.back().iteration;
  state.counters["ms_per_iteration"] =
      summary.iterations.size() > 1
          ? 1e3 * (summary.iterations.back().elapsed_s - summary.iterations.front().elapsed_s) /
                static_cast<double>(summary.iterations.size() - 1)
          : 0.0;
}
BENCHMARK(BM_MackeyGlassTrain)
    ->ArgNames({"bell", "jang", "iters", "target_ppm", "joint"})
    ->Args({0, 0, 100, 0, 1})
    ->Args({1, 0, 100, 0, 1})
    ->Args({0, 0, 100, 0, 0})
    ->Args({0, 1, 500, 0, 1})
    ->Args({1, 1, 500, 0, 1})
    ->Args({0, 0, 100, 2600, 1})
    ->Args({0, 1, 500, 2600, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// One hybrid iteration (LS, Ceres step, LS, RMSE) on N samples of a smooth 4-input map, with a
// 20-rule scatter model. Args {N, cap}: cap = premise_max_samples (0: the Ceres step sees every
// row, its Jacobian is 8 N P bytes; else an evenly strided subset of that many rows, so that the
// memory is bounded and only the blocked least squares and the RMSE see all N rows). Peak RSS is
// per process: run one N per process to read it.
void BM_HybridIterationScaling(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  anfis::Random rng(42);
  Dataset data;
  data.input_names = {"a", "b", "c", "d"};
  data.output_name = "y";
  data.x.resize(static_cast<Eigen::Index>(n), 4);
  data.y.resize(static_cast<Eigen::Index>(n));
  for (Eigen::Index k = 0; k < data.x.rows(); ++k) {
    for (Eigen::Index i = 0; i < 4; ++i) data.x(k, i) = rng.Uniform();
    data.y(k) = std::sin(3 * data.x(k, 0)) * data.x(k, 1) + data.x(k, 2) * data.x(k, 3);
  }
  AnfisModel initial =
      AnfisModel::Scatter({{"a", "", 0}, {"b", "", 0}, {"c", "", 0}, {"d", "", 0}}, 20);
  anfis::Random centres(7);
  for (size_t r = 0; r < 20; ++r) {
    for (size_t i = 0; i < 4; ++i)
      initial.set_mf(i, r, MembershipFunction::Gaussian(centres.Uniform(), 0.3));
  }
  TrainOptions options;
  options.max_iterations = 1;
  options.ceres_iterations_per_step = 1;
  options.premise_max_samples = static_cast<size_t>(state.range(1));
  for (auto _ : state) {
    AnfisModel model = initial;
    const TrainSummary s = TrainHybrid(data, nullptr, options, &model);
    benchmark::DoNotOptimize(s.best_train_rmse);
  }
  state.counters["peak_rss_mb"] = PeakRssMb();
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
}
BENCHMARK(BM_HybridIterationScaling)
    ->ArgNames({"n", "cap"})
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 10000}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The premise Jacobian alone (residuals and the N x P premise block, EvaluatePremiseJacobian),
// analytic (runtime/sugeno_gradient.h) against autodiff (ceres::Jet<double, 8>), side by side.
// Args {model, jacobian (0 analytic, 1 autodiff), threads}; model 0: an observer-sized scatter
// model, 20 rules x 5 inputs, Gaussian (200 premise parameters), 30000 samples of a smooth map;
// 1 / 2: Mackey-Glass, 2 MFs per input (16 rules x 4 inputs), Gaussian (16 parameters) / bell
// (24), on Jang's 500 training samples. Counter items_per_second = samples/s.
void BM_PremiseJacobian(benchmark::State& state) {
  using anfis::trainer::PremiseJacobian;
  const int64_t which = state.range(0);
  Dataset data;
  AnfisModel model;
  if (which == 0) {
    anfis::Random rng(43);
    data.input_names = {"a", "b", "c", "d", "e"};
    data.output_name = "y";
    data.x.resize(30000, 5);
    data.y.resize(30000);
    for (Eigen::Index k = 0; k < data.x.rows(); ++k) {
      for (Eigen::Index i = 0; i < 5; ++i) data.x(k, i) = rng.Uniform();
      data.y(k) =
          std::sin(3 * data.x(k, 0)) * data.x(k, 1) + data.x(k, 2) * data.x(k, 3) - data.x(k, 4);
    }
    model = AnfisModel::Scatter(
        {{"a", "", 0}, {"b", "", 0}, {"c", "", 0}, {"d", "", 0}, {"e", "", 0}}, 20);
    anfis::Random centres(8);
    for (size_t r = 0; r < 20; ++r) {
      for (size_t i = 0; i < 5; ++i)
        model.set_mf(i, r, MembershipFunction::Gaussian(centres.Uniform(), 0.3));
    }
    anfis::trainer::FitConsequents(data, anfis::trainer::LeastSquaresOptions{}, &model);
  } else {
    const MackeyGlass& mg = Data();
    if (!mg.ok) {
      state.SkipWithError("data/benchmarks/mackey-glass/ not found (run from the repo root)");
      return;
    }
    data = mg.train;
    GridOptions grid;
    grid.mfs_per_input = {2};
    grid.mf_kind = KindOf(which - 1);
    model = anfis::trainer::InitGrid(data, grid);
  }
  const PremiseJacobian method =
      state.range(1) == 0 ? PremiseJacobian::kAnalytic : PremiseJacobian::kAutodiff;
  Eigen::VectorXd residuals;
  anfis::trainer::RowMatrix jacobian;
  for (auto _ : state) {
    anfis::trainer::EvaluatePremiseJacobian(model, data, method, static_cast<int>(state.range(2)),
                                            2048, &residuals, &jacobian);
    benchmark::DoNotOptimize(jacobian.data());
  }
  state.counters["premise_params"] = static_cast<double>(jacobian.cols());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(data.num_samples()));
}
BENCHMARK(BM_PremiseJacobian)
    ->ArgNames({"model", "autodiff", "threads"})
    ->Args({0, 0, 1})
    ->Args({0, 1, 1})
    ->Args({0, 0, 2})
    ->Args({0, 1, 2})
    ->Args({1, 0, 1})
    ->Args({1, 1, 1})
    ->Args({2, 0, 1})
    ->Args({2, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
