#include "anfis/trainer/dataset.h"

#include <cmath>
#include <set>
#include <string>

#include "anfis/core/util/error.h"

namespace anfis::trainer {

Dataset Dataset::FromTable(const Eigen::MatrixXd& table, std::vector<std::string> names) {
  if (table.cols() < 2) {
    throw Error("Dataset::FromTable", "a table needs at least one input column and the target");
  }
  const size_t n = static_cast<size_t>(table.cols()) - 1;
  if (names.empty()) {
    for (size_t i = 0; i < n; ++i) names.push_back("x" + std::to_string(i + 1));
    names.push_back("y");
  }
  if (names.size() != n + 1) {
    throw Error("Dataset::FromTable", "expected " + std::to_string(n + 1) + " names, found " +
                                          std::to_string(names.size()));
  }
  Dataset data;
  data.output_name = names.back();
  names.pop_back();
  data.input_names = std::move(names);
  data.x = table.leftCols(static_cast<Eigen::Index>(n));
  data.y = table.col(static_cast<Eigen::Index>(n));
  return data;
}

Dataset Dataset::FromRegressionData(const RegressionData& data) {
  if (data.x.size() != data.num_rows * data.num_inputs || data.y.size() != data.num_rows ||
      data.input_names.size() != data.num_inputs) {
    throw Error("Dataset::FromRegressionData", "inconsistent sizes");
  }
  Dataset out;
  out.input_names = data.input_names;
  out.output_name = data.target_name;
  out.x = Eigen::Map<const RowMatrix>(data.x.data(), static_cast<Eigen::Index>(data.num_rows),
                                      static_cast<Eigen::Index>(data.num_inputs));
  out.y =
      Eigen::Map<const Eigen::VectorXd>(data.y.data(), static_cast<Eigen::Index>(data.num_rows));
  return out;
}

void Dataset::Validate(const std::string& where) const {
  if (x.rows() == 0 || x.cols() == 0) throw Error(where, "the data set is empty");
  if (y.size() != x.rows()) {
    throw Error(
        where, "x has " + std::to_string(x.rows()) + " rows but y has " + std::to_string(y.size()));
  }
  if (input_names.size() != num_inputs()) {
    throw Error(where, "expected " + std::to_string(num_inputs()) + " input names, found " +
                           std::to_string(input_names.size()));
  }
  std::set<std::string> seen;
  for (const std::string& name : input_names) {
    if (name.empty()) throw Error(where, "an input has an empty name");
    if (!seen.insert(name).second) throw Error(where, "input name '" + name + "' is repeated");
  }
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      if (!std::isfinite(x(r, c))) {
        throw Error(where, "non-finite value in row " + std::to_string(r + 1) + ", input '" +
                               input_names[static_cast<size_t>(c)] + "'");
      }
    }
    if (!std::isfinite(y(r))) {
      throw Error(where, "non-finite value in row " + std::to_string(r + 1) + ", output '" +
                             output_name + "'");
    }
  }
}

DataRange ComputeRange(const Dataset& data) {
  DataRange range;
  range.min = data.x.colwise().minCoeff().transpose();
  range.max = data.x.colwise().maxCoeff().transpose();
  return range;
}

}  // namespace anfis::trainer
