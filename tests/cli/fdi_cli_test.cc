// The FDI subcommands of the `anfis` binary end to end: `validate` (exit code agreeing with its
// verdict, JUnit XML, Markdown report, one CSV trace per run), `emit` (two generated files,
// byte-identical from run to run) and `calibrate` (a loadable configuration; nothing written
// when the input is broken). Run from the source tree, as CTest does.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/log/log.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "support/cli_runner.h"

namespace anfis {
namespace {

namespace fs = std::filesystem;

using Outcome = CliOutcome;

class FdiCliTest : public CliTest {
 protected:
  FdiCliTest() : CliTest("anfis_fdi_cli_test_") {}
};

// The number of runs and whether a campaign is listed, read from the spec itself, so that the
// test follows the spec as it grows.
struct SpecShape {
  std::vector<std::string> run_names;
  bool campaign = false;
  bool random_days = false;  // false_alarm_campaign.random_days: one more testcase and line
};

SpecShape ShapeOf(const std::string& spec_path) {
  const nlohmann::json spec = nlohmann::json::parse(ReadFile(spec_path));
  SpecShape s;
  for (const auto& r : spec["runs"]) {
    const nlohmann::json scenario = nlohmann::json::parse(ReadFile(r["scenario"]));
    s.run_names.push_back(scenario["name"]);
  }
  s.campaign = spec.contains("false_alarm_campaign");
  s.random_days = s.campaign && spec["false_alarm_campaign"].contains("random_days");
  return s;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST_F(FdiCliTest, ValidateWritesJUnitReportAndTracesAndExitsByItsVerdict) {
  const std::string spec = "models/fdi-validation.json";
  const SpecShape shape = ShapeOf(spec);
  ASSERT_FALSE(shape.run_names.empty());
  const Outcome o = Anfis("validate --spec " + spec + " --junit " + Path("x.xml") + " --report " +
                          Path("r.md") + " --traces " + Path("traces"));
  // The verdict line, "passed: N failure(s), T s" or "FAILED: N failure(s), T s".
  const bool passed = o.out.find("\npassed: 0 failure(s)") != std::string::npos;
  const bool failed = o.out.find("\nFAILED: ") != std::string::npos;
  ASSERT_NE(passed, failed) << o.out << o.err;
  // Measured when written: "passed: 0 failure(s)" and exit code 0. Whether the committed FDI
  // passes its spec is the business of the validation itself; this test holds the binary to
  // its verdict either way.
  EXPECT_EQ(o.exit_code, passed ? 0 : 1) << o.out << o.err;
  if (failed) {
    EXPECT_NE(o.err.find("error: " + spec + ": "), std::string::npos) << o.err;
    EXPECT_NE(o.out.find("\nFAIL "), std::string::npos) << o.out;
  }

  // One progress line per run, for the campaign and for its random days, on stderr (the random
  // days' counter lines are labelled "random days", not "validate: ").
  const std::size_t cases =
      shape.run_names.size() + (shape.campaign ? 1 : 0) + (shape.random_days ? 1 : 0);
  EXPECT_EQ(Count(o.err, "validate: "), cases) << o.err;

  const std::string xml = ReadFile(Path("x.xml"));
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"", 0), 0u) << xml;
  EXPECT_NE(xml.find("tests=\"" + std::to_string(cases) + "\""), std::string::npos) << xml;
  EXPECT_EQ(Count(xml, "<testcase "), cases);
  EXPECT_EQ(xml.find("failures=\"0\"") != std::string::npos, passed) << xml;
  EXPECT_EQ(Count(xml, "<failure ") == 0, passed) << xml;
  EXPECT_EQ(xml.substr(xml.size() - 13), "</testsuite>\n");

  const std::string report = ReadFile(Path("r.md"));
  EXPECT_EQ(report.rfind("# FDI closed-loop validation", 0), 0u);
  EXPECT_NE(report.find("anfis validate --spec " + spec), std::string::npos);
  for (const std::string& name : shape.run_names) {
    SCOPED_TRACE(name);
    EXPECT_NE(report.find("| " + name + " |"), std::string::npos);
    const Log trace = ReadLogCsv(Path("traces/" + name + ".csv"));
    EXPECT_GT(trace.rows(), 100u);
    EXPECT_GE(trace.IndexOf("eta_a"), 0);
    EXPECT_GE(trace.IndexOf("alarm"), 0);
  }
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(Path("traces"))) {
    files += entry.path().extension() == ".csv" ? 1 : 0;
  }
  EXPECT_EQ(files, shape.run_names.size());
}

TEST_F(FdiCliTest, ValidateWithABadSpecPathFailsNamingIt) {
  const std::string missing = Path("no-such-spec.json");
  const Outcome o = Anfis("validate --spec " + missing + " --junit " + Path("x.xml"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err.rfind("error: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find(missing), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(Path("x.xml")));

  // A spec that loads but names a missing scenario: the JSON path and the file.
  WriteFileAtomically(Path("spec.json"),
                      R"({"schema": "anfis.validation/1", "runs": [)"
                      R"({"scenario": "models/scenarios/fdi/none.json", "expect": "none"}]})");
  const Outcome bad = Anfis("validate --spec " + Path("spec.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find(Path("spec.json") + ": /runs/0/scenario: models/scenarios/fdi/none.json"),
            std::string::npos)
      << bad.err;
}

TEST_F(FdiCliTest, EmitWritesTwoFilesByteIdenticalTwice) {
  for (const char* out : {"first", "second"}) {
    const Outcome o = Anfis(std::string("emit -q --out ") + Path(out));
    ASSERT_EQ(o.exit_code, 0) << o.err;
    EXPECT_TRUE(o.out.empty()) << o.out;
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(Path("first"))) {
    ASSERT_TRUE(entry.is_regular_file());
    names.push_back(entry.path().filename().string());
  }
  ASSERT_EQ(names.size(), 2u);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const std::string a = ReadFile(Path("first/" + name));
    EXPECT_EQ(a, ReadFile(Path("second/" + name)));
    EXPECT_EQ(a.rfind("// GENERATED by anfis ", 0), 0u);
    EXPECT_NE(a.substr(0, a.find('\n')).find("DO NOT EDIT."), std::string::npos);
  }
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(Path("second"))) files += entry.is_regular_file();
  EXPECT_EQ(files, 2u);
}

TEST_F(FdiCliTest, CalibrateWritesAValidConfiguration) {
  const std::string out = Path("fdi.json");
  const Outcome o = Anfis("calibrate --fdi models/fdi.json --out " + out);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("calibrated " + out), std::string::npos) << o.out;
  const FdiConfig calibrated = LoadFdiConfig(out);
  const FdiConfig committed = LoadFdiConfig("models/fdi.json");
  EXPECT_GT(calibrated.params.actuator.eta_a_threshold, 0);
  EXPECT_TRUE(calibrated.calibration.contains("measured"));
  EXPECT_EQ(calibrated.calibration["settings"], committed.calibration["settings"]);
  // Its own settings calibrate it again to the same file.
  const Outcome again = Anfis("calibrate -q --fdi " + out + " --out " + Path("again.json"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(ReadFile(Path("again.json")), ReadFile(out));
}

TEST_F(FdiCliTest, CalibrateOfABrokenFileLeavesTheOutputUntouched) {
  const std::string out = Path("out.json");
  const std::string sentinel = "{\"previous\": \"content\"}\n";
  WriteFileAtomically(out, sentinel);

  WriteFileAtomically(Path("broken.json"), "{\"schema\": \"anfis.fdi/1\",\n");
  const Outcome syntax = Anfis("calibrate --fdi " + Path("broken.json") + " --out " + out);
  EXPECT_EQ(syntax.exit_code, 1);
  EXPECT_NE(syntax.err.find("error: " + Path("broken.json")), std::string::npos) << syntax.err;
  EXPECT_EQ(ReadFile(out), sentinel);

  // Valid JSON, invalid configuration.
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ReadFile("models/fdi.json"));
  j["mmo"]["observers"][1] = "x12";
  WriteFileAtomically(Path("repeated.json"), j.dump(2));
  const Outcome repeated = Anfis("calibrate --fdi " + Path("repeated.json") + " --out " + out);
  EXPECT_EQ(repeated.exit_code, 1);
  EXPECT_NE(repeated.err.find(Path("repeated.json") + ": /mmo/observers/1"), std::string::npos)
      << repeated.err;
  EXPECT_EQ(ReadFile(out), sentinel);

  // A valid configuration whose calibration settings name a missing scenario.
  j = nlohmann::ordered_json::parse(ReadFile("models/fdi.json"));
  j["calibration"]["settings"]["faults"][0]["scenario"] = "models/none.json";
  WriteFileAtomically(Path("late.json"), j.dump(2));
  const Outcome late = Anfis("calibrate --fdi " + Path("late.json") + " --out " + out);
  EXPECT_EQ(late.exit_code, 1);
  EXPECT_NE(late.err.find("models/none.json"), std::string::npos) << late.err;
  EXPECT_EQ(ReadFile(out), sentinel);
  // No temporary file is left beside the output.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    files += entry.path().filename().string().find("out.json") != std::string::npos;
  }
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace anfis
