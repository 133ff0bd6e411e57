// The `anfis` binary end to end: exit codes (0 ok, 1 failure, 2 usage), error messages that say
// where, files written completely or not at all, reproducible output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "anfis/core/log/log.h"
#include "anfis/core/util/atomic_file.h"
#include "support/cli_runner.h"

namespace anfis {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

// The shared runner (tests/support/cli_runner.h) with this suite's names: Run(args) is
// `anfis <args>`, Path(name) a file in the test's own folder.
class CliTest : public ::anfis::CliTest {
 protected:
  CliTest() : ::anfis::CliTest("anfis_cli_test_") {}
  Result Run(const std::string& args) const {
    const CliOutcome o = Anfis(args);
    return {o.exit_code, o.out, o.err};
  }
};

TEST_F(CliTest, HelpAndUsageErrors) {
  EXPECT_EQ(Run("--help").code, 0);
  EXPECT_EQ(Run("steady-state --help").code, 0);
  EXPECT_EQ(Run("").code, 2);  // no subcommand
  EXPECT_EQ(Run("steady-state --no-such-flag").code, 2);
  EXPECT_EQ(Run("steady-state --u1 150").code, 2);  // out of range
  const Result r = Run("simulate");                 // missing positional
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("scenario"), std::string::npos) << r.err;
}

TEST_F(CliTest, SteadyStateHoldsTheSetPoint) {
  const Result r = Run("steady-state --h3 20 --u2 10 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double h1 = j["h_cm"][0], h2 = j["h_cm"][1], h3 = j["h_cm"][2];
  const double u1 = j["u1_pct"], u2 = j["u2_pct"];
  EXPECT_DOUBLE_EQ(h3, 20.0);
  EXPECT_DOUBLE_EQ(u2, 10.0);
  // Independent mass balance with Table 1 and k = 1.362: every flow equals the one before.
  const double g2 = 2 * 981.0, a = 1.2272, k = 1.362;
  const double q12 = 0.9 * a * std::sqrt(g2 * (h1 - h2));
  const double q23 = 0.8 * a * std::sqrt(g2 * (h2 - h3));
  const double q3 = 0.3 * a * std::sqrt(g2 * h3);
  EXPECT_NEAR(q12, k * u1, 1e-9);
  EXPECT_NEAR(q23, q12, 1e-9);
  EXPECT_NEAR(q3, q23 + k * u2, 1e-9);
}

TEST_F(CliTest, BadPlantFileNamesTheJsonPath) {
  std::string text = ReadFile("models/plant/ttilp.json");
  const std::string key = "\"k1_cm3_per_pct_s\": 1.362";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "\"k1_cm3_per_pct_s\": -1");
  WriteFileAtomically(Path("bad.json"), text);
  const Result r = Run("steady-state --u1 50 --plant " + Path("bad.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.json: /k1_cm3_per_pct_s"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
}

TEST_F(CliTest, LinearizeMatchesEquationFour) {
  const Result r = Run("linearize --h3 20 --u2 10 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double T12 = j["time_constants_s"]["T12"], T3 = j["time_constants_s"]["T3"];
  EXPECT_NEAR(static_cast<double>(j["A"][0][0]), -1.0 / T12, 1e-12);
  EXPECT_NEAR(static_cast<double>(j["A"][0][1]), 1.0 / T12, 1e-12);
  EXPECT_NEAR(static_cast<double>(j["B"][0][0]), 1.362 / 615.7522, 1e-12);  // k1 / A1
  EXPECT_NEAR(static_cast<double>(j["B"][2][1]), 1.362 / 615.7522, 1e-12);  // k2 / A3
  // T3 = A3 / (beta3 a3) sqrt(2 H3 / g), eq. (4).
  EXPECT_NEAR(T3, 615.7522 / (0.3 * 1.2272) * std::sqrt(2 * 20.0 / 981.0), 1e-9);
}

TEST_F(CliTest, SimulateWritesAStrictLogAndSidecar) {
  const std::string out = Path("trace.csv");
  const Result r = Run("simulate models/scenarios/paper-results.json -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const Log log = ReadLogCsv(out);
  EXPECT_GT(log.rows(), 100u);
  EXPECT_TRUE(fs::exists(SidecarPath(out)));
}

TEST_F(CliTest, SimulateKeepsTheRigColumnsAndTheChosenOnes) {
  const std::string out = Path("trace.csv");
  ASSERT_EQ(
      Run("simulate models/scenarios/paper-results.json -q --columns h3_true_cm -o " + out).code,
      0);
  const Log log = ReadLogCsv(out);
  std::vector<std::string> expected = RigLogColumns();
  expected.push_back("h3_true_cm");
  EXPECT_EQ(log.columns, expected);
  const Result bad =
      Run("simulate models/scenarios/paper-results.json -q --columns nope -o " + out);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--columns"), std::string::npos) << bad.err;
}

TEST_F(CliTest, SimulateBadScenarioSaysWhere) {
  WriteFileAtomically(Path("s.json"),
                      "{\n  \"schema\": \"anfis.scenario/1\",\n  \"bogus\": 1\n}\n");
  const Result r = Run("simulate " + Path("s.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("s.json: /bogus"), std::string::npos) << r.err;
}

TEST_F(CliTest, ExciteIsReproducibleAndNeverClobbersAGoodLog) {
  const std::string a = Path("a.csv"), b = Path("b.csv");
  ASSERT_EQ(Run("excite -q --seed 7 --duration 600 -o " + a).code, 0);
  ASSERT_EQ(Run("excite -q --seed 7 --duration 600 -o " + b).code, 0);
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  EXPECT_EQ(ReadFile(SidecarPath(a)), ReadFile(SidecarPath(b)));
  ASSERT_EQ(Run("excite -q --seed 8 --duration 600 -o " + b).code, 0);
  EXPECT_NE(ReadFile(a), ReadFile(b));
  // A failing run (hold-min > hold-max) leaves the existing log as it was.
  const std::string before = ReadFile(a);
  const Result r = Run("excite -q --seed 9 --duration 600 --hold-min 500 --hold-max 100 -o " + a);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(ReadFile(a), before);
}

TEST_F(CliTest, TrainWritesObserverModelsAndAReport) {
  const std::string log = Path("train.csv"), check = Path("check.csv");
  ASSERT_EQ(Run("excite -q --seed 11 --duration 1500 -o " + log).code, 0);
  ASSERT_EQ(Run("excite -q --seed 12 --duration 900 -o " + check).code, 0);
  const Result r =
      Run("train -q --only x23 --log " + log + " --check " + check + " --out " + dir_.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string model = ReadFile(Path("x23.json"));
  const auto j = nlohmann::json::parse(model);
  EXPECT_EQ(j["kind"], "observer");
  EXPECT_EQ(j["output"], "h2_cm");
  EXPECT_TRUE(fs::exists(Path("training-report.md")));
  const auto report = nlohmann::json::parse(ReadFile(Path("training-report.json")));
  ASSERT_EQ(report.size(), 1u);
  EXPECT_LT(static_cast<double>(report[0]["train_rmse_cm"]), 1.0);  // cm, one step ahead
  // Same data and options: byte-identical model.
  fs::create_directories(Path("again"));
  ASSERT_EQ(
      Run("train -q --only x23 --log " + log + " --check " + check + " --out " + Path("again"))
          .code,
      0);
  EXPECT_EQ(ReadFile(Path("again/x23.json")), model);
}

TEST_F(CliTest, TrainRejectsASpecWithAnUnknownSignalBeforeTraining) {
  const std::string log = Path("train.csv");
  ASSERT_EQ(Run("excite -q --seed 11 --duration 300 -o " + log).code, 0);
  std::string spec = ReadFile("models/observers.json");
  const std::string key = "\"signal\": \"h3_cm\"";
  ASSERT_NE(spec.find(key), std::string::npos);
  spec.replace(spec.find(key), key.size(), "\"signal\": \"h4_cm\"");
  WriteFileAtomically(Path("spec.json"), spec);
  const Result r =
      Run("train -q --config " + Path("spec.json") + " --log " + log + " --out " + dir_.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("h4_cm"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("x12.json")));
}

TEST_F(CliTest, FitMackeyGlassPrintsBothErrors) {
  const std::string trn = "data/benchmarks/mackey-glass/jang-example4-data.trn";
  const std::string chk = "data/benchmarks/mackey-glass/jang-example4-data.chk";
  ASSERT_TRUE(fs::exists(trn)) << "no " << trn;
  const Result r = Run("fit -q --train " + trn + " --check " + chk +
                       " --mfs 2 --iterations 10 -o " + Path("mg.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("check RMSE"), std::string::npos) << r.out;
  EXPECT_EQ(Run("fit -q --train " + trn + " --mfs 2 --output nope -o " + Path("x.json")).code, 1);
  EXPECT_EQ(Run("fit -q --train " + trn + " -o " + Path("x.json")).code,
            1);  // neither --mfs nor --radius
}

}  // namespace
}  // namespace anfis

namespace anfis {
namespace {

// A copy of the default spec with a small search and short training, so that the test is fast.
std::string SmallSearchSpec() {
  auto spec = nlohmann::json::parse(ReadFile("models/observers.json"));
  spec["training"] = {{"iterations", 10}, {"oe_iterations", 10}, {"oe_window_s", 300}};
  spec["search"] = {{"radius", {{"min", 0.5}, {"max", 0.9}, {"step", 0.1}}},
                    {"sensor_lags", {{"min", 1}, {"max", 2}}},
                    {"evaluations", 3},
                    {"parsimony_cm_per_parameter", 0.001},
                    {"training", {{"iterations", 5}}}};
  return spec.dump(2);
}

TEST_F(CliTest, SearchWritesTheChosenStructureAsASpecThatTrainReads) {
  const std::string log = Path("train.csv"), check = Path("check.csv");
  ASSERT_EQ(Run("excite -q --seed 21 --duration 3600 -o " + log).code, 0);
  ASSERT_EQ(Run("excite -q --seed 22 --duration 1800 -o " + check).code, 0);
  WriteFileAtomically(Path("spec.json"), SmallSearchSpec());
  fs::create_directories(Path("out"));
  const Result r = Run("search -q --only x12 --config " + Path("spec.json") + " --log " + log +
                       " --check " + check + " --out " + Path("out"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(ReadFile(Path("out/structure-search.json")));
  ASSERT_EQ(report.size(), 1u);
  const auto& candidates = report[0]["candidates"];
  ASSERT_GE(candidates.size(), 2u);
  // The chosen candidate has the lowest objective among those that succeeded.
  double best = INFINITY;
  for (const auto& c : candidates) {
    if (c["ok"]) best = std::min(best, static_cast<double>(c["objective_cm"]));
  }
  EXPECT_EQ(static_cast<double>(report[0]["chosen"]["objective_cm"]), best);
  EXPECT_NE(ReadFile(Path("out/structure-search.md")).find("| x12"), std::string::npos);

  // The spec names the chosen lag depth and radius; train reads it.
  const auto chosen = nlohmann::json::parse(ReadFile(Path("out/spec.json")));
  const auto& x12 = chosen["observers"][0];
  EXPECT_EQ(x12["name"], "x12");
  int sensor_lags = 0;
  for (const auto& reg : x12["regressors"]) {
    if (reg["signal"] == "h2_cm") sensor_lags = std::max(sensor_lags, static_cast<int>(reg["lag"]));
  }
  EXPECT_EQ(sensor_lags, static_cast<int>(report[0]["chosen"]["sensor_lags"]));
  EXPECT_EQ(static_cast<double>(x12["training"]["radius"]),
            static_cast<double>(report[0]["chosen"]["radius"]));
  const Result t = Run("train -q --only x12 --config " + Path("out/spec.json") + " --log " + log +
                       " --check " + check + " --out " + Path("out"));
  ASSERT_EQ(t.code, 0) << t.err;
  const auto model = nlohmann::json::parse(ReadFile(Path("out/x12.json")));
  EXPECT_EQ(model["inputs"].size(), x12["regressors"].size());
}

TEST_F(CliTest, AcceptGatesOnTheFreeRunRmse) {
  const std::string log = Path("train.csv"), check = Path("check.csv");
  ASSERT_EQ(Run("excite -q --seed 31 --duration 3600 -o " + log).code, 0);
  ASSERT_EQ(Run("excite -q --seed 32 --duration 1800 -o " + check).code, 0);
  WriteFileAtomically(Path("spec.json"), SmallSearchSpec());
  ASSERT_EQ(Run("train -q --only x32 --config " + Path("spec.json") + " --log " + log +
                " --check " + check + " --out " + dir_.string())
                .code,
            0);
  const Result pass = Run("accept --models " + dir_.string() + " --log " + check +
                          " --reference true --max-rmse 50 --report " + Path("v"));
  ASSERT_EQ(pass.code, 0) << pass.err;
  EXPECT_NE(pass.out.find("x32"), std::string::npos);
  const auto report = nlohmann::json::parse(ReadFile(Path("v.json")));
  EXPECT_TRUE(report["passed"]);
  const double rmse = report["results"][0]["free_run_rmse_cm"];
  EXPECT_GT(rmse, 0.0);
  // A bound below the measured figure fails, and the message names the model and the log.
  const Result fail = Run("accept -q --models " + Path("x32.json") + " --log " + check +
                          " --reference true --max-rmse " + std::to_string(rmse / 2));
  EXPECT_EQ(fail.code, 1);
  EXPECT_NE(fail.err.find("x32 on " + check), std::string::npos) << fail.err;
  // A static model is refused.
  EXPECT_EQ(Run("accept --models models/plant/ttilp.json --log " + check).code, 1);
}

}  // namespace
}  // namespace anfis
