// `anfis emit --model` end to end: the x23 run writes the golden header, twice the same bytes;
// every bad input (excluded options, a missing or invalid model, a value float cannot hold, bad
// names) exits non-zero with a message that says where, writing nothing.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "anfis/core/model/model_json.h"
#include "anfis/core/util/atomic_file.h"
#include "support/cli_runner.h"  // tests/cli

namespace anfis {
namespace {

namespace fs = std::filesystem;

class EmitModelCliTest : public CliTest {
 protected:
  EmitModelCliTest() : CliTest("anfis_emit_model_cli_") {}

  // Runs `anfis emit <args> --out <dir>/<out>`.
  CliOutcome Emit(const std::string& args, const std::string& out = "out") const {
    return Anfis("emit " + args + " --out " + Path(out));
  }
  bool NothingWritten() const { return !fs::exists(dir_ / "out") || fs::is_empty(dir_ / "out"); }
};

TEST_F(EmitModelCliTest, X23WritesTheGoldenHeaderTwiceTheSame) {
  CliOutcome r = Emit("--model models/observers/x23.json --prefix x23_");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadFile(Path("out/x23_model.h")), ReadFile("tests/golden/x23_model.h"))
      << "update with tests/golden/update.sh <build-dir>";
  r = Emit("--model models/observers/x23.json --prefix x23_", "again");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadFile(Path("again/x23_model.h")), ReadFile(Path("out/x23_model.h")));
  // Only the one header.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "out"), fs::directory_iterator()), 1);
}

TEST_F(EmitModelCliTest, ScalarNamespaceAndPrefixApply) {
  const CliOutcome r = Emit(
      "--model models/examples/static_grid.json --scalar float --namespace fw::q23 --prefix q_");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string h = ReadFile(Path("out/q_model.h"));
  EXPECT_NE(h.find("using Scalar = float;"), std::string::npos);
  EXPECT_NE(h.find("namespace fw::q23 {"), std::string::npos);
  EXPECT_NE(h.find("kMfParams[12] = {"), std::string::npos);
}

TEST_F(EmitModelCliTest, ModelExcludesTheFdiOptions) {
  for (const char* other :
       {"--models models/observers", "--fdi models/fdi.json", "--include-prefix gen/"}) {
    const CliOutcome r = Emit(std::string("--model models/observers/x23.json ") + other);
    EXPECT_EQ(r.exit_code, 2) << other << ": " << r.err;
    EXPECT_NE(r.err.find("--model excludes"), std::string::npos) << r.err;
    EXPECT_TRUE(NothingWritten()) << other;
  }
}

TEST_F(EmitModelCliTest, MissingModelNamesTheFile) {
  const CliOutcome r = Emit("--model " + Path("no-such-model.json"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("no-such-model.json"), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
}

TEST_F(EmitModelCliTest, InvalidModelNamesFileAndField) {
  std::string text = ReadFile("models/examples/static_grid.json");
  const std::string from = "\"sigma\": 0.85";
  text.replace(text.find(from), from.size(), "\"sigma\": -0.85");
  WriteFileAtomically(Path("bad.json"), text);
  const CliOutcome r = Emit("--model " + Path("bad.json"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("bad.json: /inputs/0/mfs/0/sigma"), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
}

TEST_F(EmitModelCliTest, ValueBeyondFloatIsAnErrorInFloatOnly) {
  AnfisModel m = LoadModel("models/examples/static_grid.json");
  m.mutable_consequents()[2] = 3e200;
  SaveModel(m, Path("huge.json"));
  CliOutcome r = Emit("--model " + Path("huge.json") + " --scalar float");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  char value[32];
  std::snprintf(value, sizeof value, "%.17g", 3e200);  // as the emitter prints it
  EXPECT_NE(r.err.find(std::string("huge.json: emit --scalar float: the value ") + value +
                       " is not a finite float"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(NothingWritten());
  r = Emit("--model " + Path("huge.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(EmitModelCliTest, BadNamespaceAndPrefixAreErrors) {
  CliOutcome r = Emit("--model models/observers/x23.json --namespace 'a::'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--namespace"), std::string::npos) << r.err;
  r = Emit("--model models/observers/x23.json --prefix ../up_");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--prefix"), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
  EXPECT_FALSE(fs::exists(dir_ / "up_model.h"));
}

}  // namespace
}  // namespace anfis
