// Jang's Mackey-Glass benchmark (data/benchmarks/mackey-glass/, see its README): 4 inputs
// x(t-18), x(t-12), x(t-6), x(t) -> x(t+6), 500 training and 500 checking rows. With 2 MFs per
// input (16 rules, grid) the hybrid learner must reach the accuracy of Jang's published model
// (0.00148 train / 0.00163 check RMSE): the checking RMSE bound below fails CI on a regression.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "anfis/trainer/hybrid_trainer.h"
#include "anfis/trainer/initialization.h"

namespace anfis::trainer {
namespace {

constexpr char kDir[] = "data/benchmarks/mackey-glass/";

// Whitespace-separated numbers, 5 per row.
Dataset ReadSet(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> values;
  double v = 0.0;
  while (in >> v) values.push_back(v);
  EXPECT_TRUE(in.eof()) << path << ": not all numbers";
  EXPECT_EQ(values.size() % 5, 0u) << path;
  Eigen::MatrixXd table(static_cast<Eigen::Index>(values.size() / 5), 5);
  for (Eigen::Index r = 0; r < table.rows(); ++r) {
    for (Eigen::Index c = 0; c < 5; ++c) table(r, c) = values[static_cast<size_t>(r * 5 + c)];
  }
  return Dataset::FromTable(table, {"x_t-18", "x_t-12", "x_t-6", "x_t", "x_t+6"});
}

TEST(MackeyGlassTest, TwoGaussianMfsPerInputReachJangsCheckingError) {
  const std::string trn = std::string(kDir) + "jang-example4-data.trn";
  const std::string chk = std::string(kDir) + "jang-example4-data.chk";
  ASSERT_TRUE(std::filesystem::exists(trn) && std::filesystem::exists(chk))
      << "benchmark data not found: " << trn << " (tests run from the repository root)";
  const Dataset train = ReadSet(trn);
  const Dataset check = ReadSet(chk);
  ASSERT_EQ(train.num_samples(), 500u);
  ASSERT_EQ(check.num_samples(), 500u);
  GridOptions grid;
  grid.mfs_per_input = {2};
  AnfisModel model = InitGrid(train, grid);
  ASSERT_EQ(model.num_rules(), 16u);
  TrainOptions options;         // defaults: Ceres LM (joint) + least squares
  options.max_iterations = 45;  // reaches about 0.00151; 76 iterations converge to 0.00148
  const TrainSummary s = TrainHybrid(train, &check, options, &model);
  RecordProperty("train_rmse", std::to_string(s.best_train_rmse));
  RecordProperty("check_rmse", std::to_string(s.best_check_rmse));
  EXPECT_EQ(s.num_premise_parameters + s.num_consequent_parameters, 16u + 80u);
  EXPECT_LE(s.best_check_rmse, 0.0016) << s.BriefReport();
  EXPECT_LE(s.best_train_rmse, 0.0016) << s.BriefReport();
  // The initial grid model with its first least-squares fit is already within 0.0026.
  ASSERT_FALSE(s.iterations.empty());
  EXPECT_LE(s.iterations.front().check_rmse, 0.0026);
}

}  // namespace
}  // namespace anfis::trainer
