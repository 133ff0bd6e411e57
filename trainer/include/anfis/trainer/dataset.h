// A training set for a static map: a dense regressor matrix (one row per sample, one column per
// named input, in the units of the signals, e.g. cm and %) and the target of every row.
//
// Storage is Eigen, row-major, owned by the Dataset: a sample is one contiguous row, which is
// what the forward pass (runtime/sugeno.h) reads. Engines that must not hold a second N-sized
// copy (the least-squares accumulation of eq. (14)-(15), RMSE evaluation) read the data in fixed
// blocks of rows (RowBlocks), so that their extra memory depends on the block size, not on N.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "anfis/core/log/table.h"

namespace anfis::trainer {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Dataset {
  std::vector<std::string> input_names;  // one per column of x, unique and non-empty
  std::string output_name;               // name of y (a column name or a signal)
  RowMatrix x;                           // [num_samples x num_inputs], signal units
  Eigen::VectorXd y;                     // [num_samples], units of the output

  size_t num_samples() const { return static_cast<size_t>(x.rows()); }
  size_t num_inputs() const { return static_cast<size_t>(x.cols()); }

  // Builds a data set from a table whose last column is the target. Names default to "x1" ...
  // "xn" and "y" when `names` is empty; otherwise names.size() == table.cols().
  static Dataset FromTable(const Eigen::MatrixXd& table, std::vector<std::string> names = {});

  // The same samples as core's row-major RegressionData (a table's columns, an observer's
  // series-parallel regressors; core/log/table.h, core/model/observer_data.h).
  static Dataset FromRegressionData(const RegressionData& data);

  // Throws anfis::Error(where, ...) on inconsistent sizes, an empty set, missing or duplicate
  // names, or a NaN / infinite value (naming its row and column, rows counted from 1).
  void Validate(const std::string& where) const;
};

// Column minima and maxima of x (the data range used for input scaling).
struct DataRange {
  Eigen::VectorXd min;
  Eigen::VectorXd max;
};
DataRange ComputeRange(const Dataset& data);

// A fixed partition of [0, num_rows) into blocks of block_rows rows (the last one shorter). The
// partition depends only on num_rows and block_rows, never on a thread count, so that reductions
// over blocks in block order are bit-identical however the blocks are scheduled.
struct RowBlocks {
  size_t num_rows = 0;
  size_t block_rows = 1;

  size_t num_blocks() const {
    return block_rows == 0 ? 0 : (num_rows + block_rows - 1) / block_rows;
  }
  size_t begin(size_t block) const { return block * block_rows; }
  size_t size(size_t block) const {
    const size_t b = begin(block);
    return b + block_rows <= num_rows ? block_rows : num_rows - b;
  }
};

}  // namespace anfis::trainer
