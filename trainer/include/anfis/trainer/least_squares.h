// The linear half of hybrid learning (paper section IV): with the premise (MF parameters) fixed,
// the output y = sum_r wbar_r (sum_i p_{r,i} z_i + q_r) of eqs. (14)-(15) is linear in the
// consequents, so they are the least-squares solution of X theta = y, where row k of X is
// runtime::SugenoConsequentRegressor of sample k (R (n + 1) columns, in the consequent layout).
//
// Normal equations (default for large N): X^T X and X^T y are accumulated block by block of rows
// (dataset.h RowBlocks), so memory is O(block_rows P + P^2) for P = R (n + 1) parameters,
// independent of N. The matrix is scaled to unit diagonal (Jacobi), a tiny relative ridge is
// added and the system is solved by LDLT: a rule that never fires (a zero column) or an input
// that is constant within a rule's support (dependent columns) yields bounded, finite
// consequents instead of a failure. Dense QR (complete orthogonal decomposition of X, the
// minimum-norm solution) is used for small problems, where it is more accurate.
//
// Threads: blocks are computed in parallel, but each block's partial sums come from one thread
// and are added in block order, so the result is bit-identical for any num_threads.
#pragma once

#include <cstddef>
#include <string>

#include "anfis/core/model/anfis_model.h"
#include "anfis/trainer/dataset.h"

namespace anfis::trainer {

enum class LeastSquaresMethod {
  kAuto,             // dense QR when N * P <= dense_max_entries, else normal equations
  kNormalEquations,  // blocked X^T X, X^T y and LDLT with a relative ridge
  kDenseQr,          // complete orthogonal decomposition of the whole X (N * P doubles)
};

struct LeastSquaresOptions {
  LeastSquaresMethod method = LeastSquaresMethod::kAuto;  // see LeastSquaresMethod
  size_t dense_max_entries = 4000000;  // kAuto: largest N * P solved by dense QR (32 MB)
  size_t block_rows = 2048;            // rows per accumulation block (memory, not result)
  double relative_ridge = 1e-12;       // ridge added to the unit-diagonal normal matrix
  int num_threads = 2;                 // worker threads (>= 1); the result does not depend on it

  bool IsValid(std::string* error) const;
};

struct LeastSquaresSummary {
  bool used_dense_qr = false;  // which path solved the problem
  size_t num_parameters = 0;   // P = R (n + 1)
  size_t rank = 0;             // numerical rank (QR path; P for the normal equations)
  size_t zero_columns = 0;     // regressor columns that are identically 0 (rules never firing)
  double train_rmse = 0.0;     // RMSE of the fitted model on the data, units of y
};

// Replaces the consequents of *model with the least-squares fit to `data` (premise unchanged).
// The model must be valid and have data.num_inputs() inputs; throws Error if not, if the
// forward pass fails on a sample, or if the solution is not finite.
LeastSquaresSummary FitConsequents(const Dataset& data, const LeastSquaresOptions& options,
                                   AnfisModel* model);

// The normal equations of the consequent fit, fed block by block by the caller: for data that
// are not in one Dataset (several logs, a stream). Memory O(P^2) plus the block. The result
// depends on the order of the blocks (floating-point addition), so feed them in a fixed order.
class ConsequentNormalEquations {
 public:
  // `model` fixes the premise; it must outlive this object and keep its premise unchanged.
  explicit ConsequentNormalEquations(const AnfisModel& model);

  // Adds rows x (signal units, model.num_inputs() columns) with targets y. Throws Error on a
  // size mismatch or when the forward pass fails on a row.
  void AddBlock(const Eigen::Ref<const RowMatrix>& x, const Eigen::Ref<const Eigen::VectorXd>& y);
  size_t num_samples() const { return num_samples_; }

  // Solves as FitConsequents does (Jacobi scaling, relative ridge, LDLT) and writes the
  // consequents into *model (which must have the same structure as the constructor's model).
  LeastSquaresSummary Solve(double relative_ridge, AnfisModel* model) const;

 private:
  const AnfisModel& model_;
  Eigen::MatrixXd gram_;
  Eigen::VectorXd rhs_;
  size_t num_samples_ = 0;
};

// Root-mean-square error of the model on the data, accumulated in fixed blocks (bit-identical
// for any num_threads). Returns +infinity when the forward pass fails on some sample.
double ComputeRmse(const AnfisModel& model, const Dataset& data, int num_threads = 1,
                   size_t block_rows = 2048);

}  // namespace anfis::trainer
