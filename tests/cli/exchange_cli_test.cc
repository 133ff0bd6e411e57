// `anfis export` and `anfis import` end to end (issue 5, section 1.4): a committed observer goes
// out as .fis and .fll and comes back as an observer that evaluates exactly like the static copy
// the file holds, goes through `anfis emit` in place of the committed one, and bad input gives a
// clear error with the file's line, a non-zero exit and no output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/imex/static_model.h"
#include "anfis/core/model/model_json.h"
#include "anfis/core/model/observer_data.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/random.h"
#include "support/cli_runner.h"

namespace anfis {
namespace {

namespace fs = std::filesystem;

class ExchangeCliTest : public CliTest {
 protected:
  ExchangeCliTest() : CliTest("anfis_exchange_cli_test_") {}
};

// Outputs of `a` and `b` on random inputs in the ranges of `a`'s static form: equal bit for bit.
void ExpectSameOutputs(const AnfisModel& a, const AnfisModel& b) {
  ASSERT_EQ(a.num_inputs(), b.num_inputs());
  const std::vector<std::pair<double, double>> ranges = imex::InputRanges(a);
  Random rng(7);
  for (int k = 0; k < 2000; ++k) {
    std::vector<double> x;
    for (const auto& r : ranges) x.push_back(rng.Uniform(r.first, r.second));
    ASSERT_EQ(a.Evaluate(x), b.Evaluate(x)) << k;
  }
}

TEST_F(ExchangeCliTest, ObserverGoesOutAsFisAndComesBackAsTheSameObserver) {
  const AnfisModel original = LoadModel("models/observers/x12.json");
  const CliOutcome e = Anfis("export models/observers/x12.json -o " + Path("x12.fis"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.err.find("left out: input scaling"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("left out: observer structure"), std::string::npos) << e.err;
  EXPECT_NE(ReadFile(Path("x12.fis")).find("[System]"), std::string::npos);

  // Regressors parsed from the input names the export wrote (self[k-1], h2_cm[k], ...).
  const CliOutcome i =
      Anfis("import " + Path("x12.fis") + " -o " + Path("x12.json") + " --observer h1_cm");
  ASSERT_EQ(i.exit_code, 0) << i.err;
  const AnfisModel back = LoadModel(Path("x12.json"));
  EXPECT_EQ(back.kind(), ModelKind::kObserver);
  EXPECT_EQ(back.output(), "h1_cm");
  EXPECT_EQ(back.sample_time_s(), 1.0);
  ASSERT_EQ(back.num_inputs(), original.num_inputs());
  for (size_t k = 0; k < back.num_inputs(); ++k) {
    EXPECT_EQ(back.inputs()[k].signal, original.inputs()[k].signal) << k;
    EXPECT_EQ(back.inputs()[k].lag, original.inputs()[k].lag) << k;
  }
  // The file holds the static copy exactly (17 digits); the original differs by the rounding of
  // folding the scaling in (tests/core/imex_*).
  ExpectSameOutputs(imex::ToStaticModel(original).model, back);
}

TEST_F(ExchangeCliTest, FllNeedsTheRegressorsSpelledOut) {
  ASSERT_EQ(Anfis("export models/observers/x23.json -q -o " + Path("x23.fll")).exit_code, 0);
  // fuzzylite names cannot hold brackets: the export renamed the inputs, so the import cannot
  // read the regressors from them and says how to give them.
  const CliOutcome bare =
      Anfis("import " + Path("x23.fll") + " -o " + Path("x23.json") + " --observer h2_cm");
  EXPECT_EQ(bare.exit_code, 1);
  EXPECT_NE(bare.err.find("--regressors"), std::string::npos) << bare.err;
  EXPECT_FALSE(fs::exists(Path("x23.json")));

  const AnfisModel original = LoadModel("models/observers/x23.json");
  std::string regs;
  for (const ModelInput& in : original.inputs()) {
    regs += (regs.empty() ? "" : ",") + in.signal + ":" + std::to_string(in.lag);
  }
  const CliOutcome ok = Anfis("import " + Path("x23.fll") + " -o " + Path("x23.json") +
                              " --observer h2_cm --regressors " + regs);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const AnfisModel back = LoadModel(Path("x23.json"));
  EXPECT_EQ(back.kind(), ModelKind::kObserver);
  ExpectSameOutputs(imex::ToStaticModel(original).model, back);
}

TEST_F(ExchangeCliTest, ImportedObserverGoesThroughEmit) {
  fs::create_directories(Path("models"));
  fs::copy("models/observers", Path("models"), fs::copy_options::recursive);
  ASSERT_EQ(Anfis("export models/observers/x31.json -q -o " + Path("x31.fis")).exit_code, 0);
  ASSERT_EQ(
      Anfis("import " + Path("x31.fis") + " -q -o " + Path("models/x31.json") + " --observer h3_cm")
          .exit_code,
      0);
  const CliOutcome emit =
      Anfis("emit --models " + Path("models") + " --fdi models/fdi.json --out " + Path("gen"));
  ASSERT_EQ(emit.exit_code, 0) << emit.err;
  const std::string tables = ReadFile(Path("gen/fdi_tables.h"));
  EXPECT_NE(tables.find("kX31"), std::string::npos);
}

TEST_F(ExchangeCliTest, BadInputIsAnErrorWithItsLineAndWritesNothing) {
  ASSERT_EQ(Anfis("export models/observers/x12.json -q -o " + Path("x12.fis")).exit_code, 0);
  std::string text = ReadFile(Path("x12.fis"));
  const std::string from = "AndMethod='prod'";
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "AndMethod='min'");
  WriteFileAtomically(Path("bad.fis"), text);
  int line = 1;
  for (size_t k = 0; k < at; ++k) line += text[k] == '\n';

  const CliOutcome r = Anfis("import " + Path("bad.fis") + " -o " + Path("bad.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.fis:" + std::to_string(line) + ": AndMethod"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("bad.json")));

  // A good model is never overwritten by a failed import.
  WriteFileAtomically(Path("keep.json"), ReadFile("models/observers/x12.json"));
  EXPECT_EQ(Anfis("import " + Path("bad.fis") + " -o " + Path("keep.json")).exit_code, 1);
  EXPECT_EQ(ReadFile(Path("keep.json")), ReadFile("models/observers/x12.json"));

  // Usage: an unknown extension needs --from / --to; a missing file is an error.
  EXPECT_EQ(Anfis("export models/observers/x12.json -o " + Path("x12.txt")).exit_code, 1);
  EXPECT_EQ(Anfis("export models/observers/x12.json --to xml -o " + Path("x")).exit_code, 2);
  EXPECT_EQ(Anfis("import " + Path("none.fis") + " -o " + Path("n.json")).exit_code, 1);
  // Regressors: one per input, each signal:lag with a lag of digits.
  for (const char* regs :
       {"h2_cm:1", "self:1,h2_cm,h2_cm:1,u1_pct:1,u2_pct:1",
        "self:1,h2_cm:-1,h2_cm:1,u1_pct:1,u2_pct:1", "self:1,2h:0,h2_cm:1,u1_pct:1,u2_pct:1"}) {
    const CliOutcome bad = Anfis("import " + Path("x12.fis") + " -o " + Path("n.json") +
                                 " --observer h1_cm --regressors " + regs);
    EXPECT_EQ(bad.exit_code, 1) << regs;
    EXPECT_NE(bad.err.find("--regressors"), std::string::npos) << regs << ": " << bad.err;
  }
  EXPECT_FALSE(fs::exists(Path("n.json")));
  EXPECT_EQ(Anfis("import " + Path("x12.fis") + " -q -o " + Path("n.json") +
                  " --observer h1_cm --regressors self:1,h2_cm:0,h2_cm:1,u1_pct:1,u2_pct:1")
                .exit_code,
            0);
}

// --ranges-from: the Range lines are the span of the observer's regressors over the logs (what
// Octave's evalfis accepts, and where the model is meant to work), the default the MF hull.
TEST_F(ExchangeCliTest, RangesFromLogsAreTheSpanOfTheRegressors) {
  const std::string log = "data/openloop-test-seed201.csv";
  const CliOutcome e =
      Anfis("export models/observers/x31.json -o " + Path("x31.fis") + " --ranges-from " + log);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.err.find("input ranges: the span of"), std::string::npos) << e.err;
  const AnfisModel x31 = LoadModel("models/observers/x31.json");
  const SeriesParallelData d =
      MakeSeriesParallelData(x31.output(), ModelRegressors(x31), ReadLogs({log}));
  const std::string text = ReadFile(Path("x31.fis"));
  size_t at = 0;
  for (size_t i = 0; i < x31.num_inputs(); ++i) {
    double lo = d.data.X(0, i), hi = lo;
    for (size_t k = 0; k < d.data.num_rows; ++k) {
      lo = std::min(lo, d.data.X(k, i));
      hi = std::max(hi, d.data.X(k, i));
    }
    at = text.find("Range=[", at);
    ASSERT_NE(at, std::string::npos) << "input " << i;
    double lo_file = 0, hi_file = 0;
    ASSERT_EQ(std::sscanf(text.c_str() + at, "Range=[%lf %lf]", &lo_file, &hi_file), 2);
    EXPECT_EQ(lo_file, lo) << x31.inputs()[i].name;
    EXPECT_EQ(hi_file, hi) << x31.inputs()[i].name;
    ++at;
  }
  // u1[k-1] spans 0 ... 100 % on the rig; the MF hull of the default does not reach 0.
  ASSERT_EQ(Anfis("export models/observers/x31.json -q -o " + Path("hull.fis")).exit_code, 0);
  EXPECT_NE(ReadFile(Path("hull.fis")), text);

  const CliOutcome static_model = Anfis("export models/examples/static_grid.json -o " +
                                        Path("s.fis") + " --ranges-from " + log);
  EXPECT_EQ(static_model.exit_code, 1);
  EXPECT_NE(static_model.err.find("--ranges-from"), std::string::npos) << static_model.err;
  EXPECT_FALSE(fs::exists(Path("s.fis")));
  const CliOutcome missing = Anfis("export models/observers/x31.json -o " + Path("m.fis") +
                                   " --ranges-from " + Path("no-such-log.csv"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("no-such-log.csv"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(Path("m.fis")));
}

}  // namespace
}  // namespace anfis
