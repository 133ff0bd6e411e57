#include "anfis/trainer/least_squares.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "anfis/core/util/error.h"
#include "parallel.h"

namespace anfis::trainer {
namespace {

constexpr char kWhere[] = "least squares";

// Blocks whose partial sums are held at once: bounds memory to kWave (B P + P^2) doubles while
// keeping the reduction order fixed (block order).
constexpr size_t kWave = 8;

void CheckModelFits(const AnfisModel& model, const Dataset& data) {
  // Only the numbers matter here; names and metadata are validated when the model is saved.
  const runtime::SugenoStatus status = runtime::ValidateSugenoView(model.View());
  if (status != runtime::SugenoStatus::kOk) {
    throw Error(kWhere, std::string("invalid model: ") + runtime::SugenoStatusString(status));
  }
  if (model.num_inputs() != data.num_inputs()) {
    throw Error(kWhere, "the model has " + std::to_string(model.num_inputs()) +
                            " inputs, the data " + std::to_string(data.num_inputs()));
  }
}

// Fills rows [0, count) of `rows_out` with the regressors of samples begin ... begin + count.
void FillRegressors(const runtime::SugenoView<double>& view, const Eigen::Ref<const RowMatrix>& x,
                    size_t begin, size_t count, RowMatrix* rows_out) {
  const size_t n = view.num_inputs;
  std::vector<double> workspace(
      runtime::SugenoWorkspaceSize(n, runtime::SugenoNumMfs(view), view.num_rules));
  for (size_t k = 0; k < count; ++k) {
    const Eigen::Index row = static_cast<Eigen::Index>(begin + k);
    const runtime::SugenoStatus status =
        runtime::SugenoFiringStrengths(view, x.row(row).data(), workspace.data());
    if (status != runtime::SugenoStatus::kOk) {
      throw Error(kWhere, std::string("forward pass failed on sample ") +
                              std::to_string(begin + k + 1) + ": " +
                              runtime::SugenoStatusString(status));
    }
    runtime::SugenoConsequentRegressor(view, workspace.data(),
                                       rows_out->row(static_cast<Eigen::Index>(k)).data());
  }
}

// Jacobi scaling to a unit diagonal makes the ridge relative to each column's own size; zero
// columns (rules that never fire) get a unit diagonal and a zero solution.
Eigen::VectorXd SolveScaledNormalEquations(const Eigen::MatrixXd& gram, const Eigen::VectorXd& rhs,
                                           double relative_ridge) {
  const Eigen::Index pi = gram.rows();
  const Eigen::VectorXd column_norm2 = gram.diagonal();
  Eigen::VectorXd d(pi);
  for (Eigen::Index i = 0; i < pi; ++i) {
    d(i) = column_norm2(i) > 0.0 ? 1.0 / std::sqrt(column_norm2(i)) : 1.0;
  }
  Eigen::MatrixXd scaled = d.asDiagonal() * gram * d.asDiagonal();
  scaled.diagonal().array() += relative_ridge;
  for (Eigen::Index i = 0; i < pi; ++i) {
    if (column_norm2(i) == 0.0) scaled(i, i) = 1.0;
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(scaled);
  Eigen::VectorXd u = ldlt.solve(d.asDiagonal() * rhs);
  if (ldlt.info() != Eigen::Success || !u.allFinite()) {
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(scaled);
    u = cod.solve(d.asDiagonal() * rhs);
  }
  Eigen::VectorXd theta = d.asDiagonal() * u;
  for (Eigen::Index i = 0; i < pi; ++i) {
    if (column_norm2(i) == 0.0) theta(i) = 0.0;
  }
  return theta;
}

}  // namespace

bool LeastSquaresOptions::IsValid(std::string* error) const {
  std::string e;
  if (block_rows == 0) e = "block_rows must be >= 1";
  if (!(relative_ridge >= 0.0 && relative_ridge < 1.0)) e = "relative_ridge must be in [0, 1)";
  if (num_threads < 1) e = "num_threads must be >= 1";
  if (error != nullptr) *error = e;
  return e.empty();
}

LeastSquaresSummary FitConsequents(const Dataset& data, const LeastSquaresOptions& options,
                                   AnfisModel* model) {
  ANFIS_CHECK(model != nullptr) << "FitConsequents needs a model";
  std::string error;
  if (!options.IsValid(&error)) throw Error(kWhere, "invalid options: " + error);
  CheckModelFits(*model, data);
  const runtime::SugenoView<double> view = model->View();
  const size_t n_samples = data.num_samples();
  const size_t p = model->num_rules() * runtime::SugenoConsequentStride(model->num_inputs());
  const Eigen::Index pi = static_cast<Eigen::Index>(p);
  LeastSquaresSummary summary;
  summary.num_parameters = p;

  const bool dense =
      options.method == LeastSquaresMethod::kDenseQr ||
      (options.method == LeastSquaresMethod::kAuto && n_samples * p <= options.dense_max_entries);
  Eigen::VectorXd theta(pi);
  Eigen::VectorXd column_norm2 = Eigen::VectorXd::Zero(pi);
  if (dense) {
    RowMatrix x(static_cast<Eigen::Index>(n_samples), pi);
    const RowBlocks blocks{n_samples, options.block_rows};
    internal::ParallelFor(blocks.num_blocks(), options.num_threads, [&](size_t b) {
      RowMatrix part(static_cast<Eigen::Index>(blocks.size(b)), pi);
      FillRegressors(view, data.x, blocks.begin(b), blocks.size(b), &part);
      x.middleRows(static_cast<Eigen::Index>(blocks.begin(b)), part.rows()) = part;
    });
    column_norm2 = x.colwise().squaredNorm().transpose();
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(x);
    theta = cod.solve(data.y);
    summary.used_dense_qr = true;
    summary.rank = static_cast<size_t>(cod.rank());
  } else {
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(pi, pi);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(pi);
    const RowBlocks blocks{n_samples, options.block_rows};
    const size_t num_blocks = blocks.num_blocks();
    std::vector<Eigen::MatrixXd> part_gram(kWave);
    std::vector<Eigen::VectorXd> part_rhs(kWave);
    for (size_t first = 0; first < num_blocks; first += kWave) {
      const size_t count = std::min(kWave, num_blocks - first);
      internal::ParallelFor(count, options.num_threads, [&](size_t slot) {
        const size_t b = first + slot;
        RowMatrix part(static_cast<Eigen::Index>(blocks.size(b)), pi);
        FillRegressors(view, data.x, blocks.begin(b), blocks.size(b), &part);
        part_gram[slot].noalias() = part.transpose() * part;
        part_rhs[slot].noalias() =
            part.transpose() *
            data.y.segment(static_cast<Eigen::Index>(blocks.begin(b)), part.rows());
      });
      for (size_t slot = 0; slot < count; ++slot) {
        gram += part_gram[slot];
        rhs += part_rhs[slot];
      }
    }
    column_norm2 = gram.diagonal();
    theta = SolveScaledNormalEquations(gram, rhs, options.relative_ridge);
    summary.rank = p;
  }
  for (Eigen::Index i = 0; i < pi; ++i) {
    if (column_norm2(i) == 0.0) {
      theta(i) = 0.0;  // a rule that never fires: its consequent is not identifiable
      ++summary.zero_columns;
    }
  }
  if (!theta.allFinite()) throw Error(kWhere, "the least-squares solution is not finite");
  std::copy(theta.data(), theta.data() + pi, model->mutable_consequents());
  summary.train_rmse = ComputeRmse(*model, data, options.num_threads, options.block_rows);
  return summary;
}

ConsequentNormalEquations::ConsequentNormalEquations(const AnfisModel& model) : model_(model) {
  const runtime::SugenoStatus status = runtime::ValidateSugenoView(model.View());
  if (status != runtime::SugenoStatus::kOk) {
    throw Error(kWhere, std::string("invalid model: ") + runtime::SugenoStatusString(status));
  }
  const Eigen::Index p = static_cast<Eigen::Index>(
      model.num_rules() * runtime::SugenoConsequentStride(model.num_inputs()));
  gram_ = Eigen::MatrixXd::Zero(p, p);
  rhs_ = Eigen::VectorXd::Zero(p);
}

void ConsequentNormalEquations::AddBlock(const Eigen::Ref<const RowMatrix>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (static_cast<size_t>(x.cols()) != model_.num_inputs() || x.rows() != y.size()) {
    throw Error(kWhere, "a block of " + std::to_string(x.rows()) + " x " +
                            std::to_string(x.cols()) + " with " + std::to_string(y.size()) +
                            " targets does not fit a model with " +
                            std::to_string(model_.num_inputs()) + " inputs");
  }
  RowMatrix part(x.rows(), gram_.cols());
  FillRegressors(model_.View(), x, 0, static_cast<size_t>(x.rows()), &part);
  gram_.noalias() += part.transpose() * part;
  rhs_.noalias() += part.transpose() * y;
  num_samples_ += static_cast<size_t>(x.rows());
}

LeastSquaresSummary ConsequentNormalEquations::Solve(double relative_ridge,
                                                     AnfisModel* model) const {
  ANFIS_CHECK(model != nullptr && model->consequents().size() == static_cast<size_t>(rhs_.size()))
      << "Solve needs a model with the structure of the accumulated one";
  LeastSquaresSummary summary;
  summary.num_parameters = static_cast<size_t>(rhs_.size());
  summary.rank = summary.num_parameters;
  const Eigen::VectorXd theta = SolveScaledNormalEquations(gram_, rhs_, relative_ridge);
  for (Eigen::Index i = 0; i < gram_.rows(); ++i) {
    if (gram_(i, i) == 0.0) ++summary.zero_columns;
  }
  if (!theta.allFinite()) throw Error(kWhere, "the least-squares solution is not finite");
  std::copy(theta.data(), theta.data() + theta.size(), model->mutable_consequents());
  summary.train_rmse = std::numeric_limits<double>::quiet_NaN();  // no data kept
  return summary;
}

double ComputeRmse(const AnfisModel& model, const Dataset& data, int num_threads,
                   size_t block_rows) {
  const runtime::SugenoView<double> view = model.View();
  const RowBlocks blocks{data.num_samples(), std::max<size_t>(block_rows, 1)};
  std::vector<double> partial(blocks.num_blocks(), 0.0);
  const size_t ws =
      runtime::SugenoWorkspaceSize(view.num_inputs, runtime::SugenoNumMfs(view), view.num_rules);
  internal::ParallelFor(blocks.num_blocks(), num_threads, [&](size_t b) {
    std::vector<double> workspace(ws);
    double sum = 0.0;
    for (size_t k = blocks.begin(b), end = k + blocks.size(b); k < end; ++k) {
      double y_hat = 0.0;
      const Eigen::Index row = static_cast<Eigen::Index>(k);
      if (runtime::SugenoEvaluate(view, data.x.row(row).data(), workspace.data(), &y_hat) !=
          runtime::SugenoStatus::kOk) {
        sum = std::numeric_limits<double>::infinity();
        break;
      }
      const double e = y_hat - data.y(row);
      sum += e * e;
    }
    partial[b] = sum;
  });
  double total = 0.0;
  for (double s : partial) total += s;
  if (data.num_samples() == 0) return 0.0;
  return std::sqrt(total / static_cast<double>(data.num_samples()));
}

}  // namespace anfis::trainer
