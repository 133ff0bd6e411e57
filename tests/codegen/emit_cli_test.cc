// `anfis emit` end to end: the default run writes the golden files, and every bad input (option,
// missing or wrong model) exits with 1 and a message that says where, writing nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "anfis/core/util/atomic_file.h"
#include "support/cli_runner.h"

namespace anfis {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string err;
};

// The shared runner (tests/support/cli_runner.h), each test in its own folder.
class EmitCliTest : public CliTest {
 protected:
  EmitCliTest() : CliTest("anfis_emit_cli_") {}

  // Runs `anfis emit <args> --out <dir>/out`.
  Result Emit(const std::string& args) const {
    const CliOutcome o = Anfis("emit " + args + " --out " + Out());
    return {o.exit_code, o.err};
  }
  std::string Out() const { return (dir_ / "out").string(); }
  bool NothingWritten() const { return !fs::exists(dir_ / "out") || fs::is_empty(dir_ / "out"); }

  // A models folder with the default observers, `replace` (x12 ...) taken from `with` ("" = left
  // out).
  std::string Models(const std::string& replace, const std::string& with) {
    const fs::path models = dir_ / "models";
    fs::create_directories(models);
    for (const char* name : {"x12", "x13", "x21", "x23", "x31", "x32"}) {
      const fs::path to = models / (std::string(name) + ".json");
      if (name != replace) {
        fs::copy_file("models/observers/" + std::string(name) + ".json", to);
      } else if (!with.empty()) {
        fs::copy_file(with, to);
      }
    }
    return models.string();
  }
};

TEST_F(EmitCliTest, DefaultRunWritesTheGoldenFiles) {
  const Result r = Emit("--models models/observers --fdi models/fdi.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadFile(Out() + "/fdi_tables.h"), ReadFile("tests/golden/fdi_tables.h"))
      << "update with tests/golden/update.sh <build-dir>";
  EXPECT_EQ(ReadFile(Out() + "/fdi.cc"), ReadFile("tests/golden/fdi.cc"));
}

TEST_F(EmitCliTest, FloatAndPrefixesNameTheFiles) {
  const Result r = Emit("--scalar float --namespace fw::fdi --prefix p7_ --include-prefix gen/");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string h = ReadFile(Out() + "/p7_fdi_tables.h");
  EXPECT_NE(h.find("using Scalar = float;"), std::string::npos);
  EXPECT_NE(h.find("namespace fw::fdi {"), std::string::npos);
  EXPECT_NE(ReadFile(Out() + "/p7_fdi.cc").find("#include \"gen/p7_fdi_tables.h\""),
            std::string::npos);
}

TEST_F(EmitCliTest, BadNamespaceIsAnErrorAndWritesNothing) {
  for (const char* ns : {"'fw::'", "'int'", "'9lives'", "'a-b'"}) {
    const Result r = Emit(std::string("--namespace ") + ns);
    EXPECT_EQ(r.code, 1) << ns << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("--namespace"), std::string::npos) << r.err;
    EXPECT_TRUE(NothingWritten()) << ns;
  }
}

TEST_F(EmitCliTest, BadPrefixIsAnErrorAndWritesNothing) {
  const Result r = Emit("--prefix ../escape_");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--prefix \"../escape_\" may hold letters, digits"), std::string::npos)
      << r.err;
  EXPECT_TRUE(NothingWritten());
  EXPECT_FALSE(fs::exists(dir_ / "escape_fdi.cc"));
}

TEST_F(EmitCliTest, BadScalarIsAUsageError) {
  const Result r = Emit("--scalar half");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--scalar"), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
}

TEST_F(EmitCliTest, MissingModelNamesTheFile) {
  const Result r = Emit("--models " + Models("x23", ""));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("x23.json"), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
}

TEST_F(EmitCliTest, ModelOfTheWrongKindNamesFileAndField) {
  Result r = Emit("--models " + Models("x31", "models/examples/static_grid.json"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("x31.json: /kind"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("must be \"observer\""), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
}

TEST_F(EmitCliTest, ObserverOfAnotherStateNamesTheOutput) {
  Result r = Emit("--models " + Models("x32", "models/observers/x21.json"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("x32.json: /output"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("must estimate h3_cm"), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
}

TEST_F(EmitCliTest, MissingFdiConfigurationNamesTheFile) {
  const Result r = Emit("--fdi " + (dir_ / "no-such-fdi.json").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("no-such-fdi.json"), std::string::npos) << r.err;
  EXPECT_TRUE(NothingWritten());
}

}  // namespace
}  // namespace anfis
