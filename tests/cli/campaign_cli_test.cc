// anfis campaign end to end: --emit-scenario writes a scenario `anfis simulate` runs, a run writes
// results, Markdown, HTML and JUnit and exits 0 without criteria, the results of shards merge to
// the report of the whole run byte for byte, the generated double code gives the interpreter's
// results, and bad input (spec, shard, results, merge) fails with where and what.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli_runner.h"

namespace anfis {
namespace {

constexpr char kTiny[] = "tests/validation/data/tiny-campaign.json";

class CampaignCliTest : public CliTest {
 protected:
  CampaignCliTest() : CliTest("campaign_cli") {}
};

// Everything after the header line (which names the FDI code).
std::string Records(const std::string& results) { return results.substr(results.find('\n') + 1); }

TEST_F(CampaignCliTest, EmitsAScenarioThatSimulateRuns) {
  const CliOutcome e =
      Anfis(std::string("campaign --spec ") + kTiny + " --emit-scenario 4 -o " + Path("s4.json"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("sensor_bias on L"), std::string::npos) << e.out;
  const std::string first = ReadFile(Path("s4.json"));
  EXPECT_NE(first.find("\"fault\": \"bias\""), std::string::npos);
  ASSERT_EQ(
      Anfis(std::string("campaign --spec ") + kTiny + " --emit-scenario 4 -o " + Path("again.json"))
          .exit_code,
      0);
  EXPECT_EQ(ReadFile(Path("again.json")), first);
  const CliOutcome sim = Anfis("simulate -q " + Path("s4.json") + " -o " + Path("t.csv"));
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  const CliOutcome bad =
      Anfis(std::string("campaign --spec ") + kTiny + " --emit-scenario 18 -o " + Path("x.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("0..17"), std::string::npos) << bad.err;
}

TEST_F(CampaignCliTest, ShardsMergeToTheWholeRunByteForByte) {
  const std::string spec = std::string("campaign --spec ") + kTiny + " -q";
  const CliOutcome whole =
      Anfis(spec + " -j 2 -o " + Path("all.jsonl") + " --report " + Path("all.md") + " --junit " +
            Path("all.xml") + " --html " + Path("all.html"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_NE(ReadFile(Path("all.md")).find("## Confusion matrix"), std::string::npos);
  EXPECT_NE(ReadFile(Path("all.html")).find("<svg"), std::string::npos);
  EXPECT_NE(ReadFile(Path("all.xml")).find("<testsuite"), std::string::npos);
  for (int k = 0; k < 3; ++k) {
    const CliOutcome s = Anfis(spec + " -j 1 --shard " + std::to_string(k) + "/3 -o " +
                               Path("s" + std::to_string(k) + ".jsonl"));
    ASSERT_EQ(s.exit_code, 0) << s.err;
  }
  const CliOutcome m =
      Anfis(std::string("campaign merge --spec ") + kTiny + " " + Path("s2.jsonl") + " " +
            Path("s0.jsonl") + " " + Path("s1.jsonl") + " -o " + Path("merged.jsonl") +
            " --report " + Path("merged.md") + " --html " + Path("merged.html"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(ReadFile(Path("merged.md")), ReadFile(Path("all.md")));
  EXPECT_EQ(ReadFile(Path("merged.html")), ReadFile(Path("all.html")));
  EXPECT_EQ(ReadFile(Path("merged.jsonl")), ReadFile(Path("all.jsonl")));

  const CliOutcome missing = Anfis(std::string("campaign merge --spec ") + kTiny + " " +
                                   Path("s0.jsonl") + " " + Path("s1.jsonl"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("shard 2/3 is missing"), std::string::npos) << missing.err;
  const CliOutcome other =
      Anfis("campaign merge --spec models/campaigns/ci.json " + Path("all.jsonl"));
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("another spec"), std::string::npos) << other.err;
  WriteFileAtomically(Path("cut.jsonl"), ReadFile(Path("all.jsonl")).substr(0, 900));
  const CliOutcome cut =
      Anfis(std::string("campaign merge --spec ") + kTiny + " " + Path("cut.jsonl"));
  EXPECT_EQ(cut.exit_code, 1);
  EXPECT_NE(cut.err.find("cut.jsonl:"), std::string::npos) << cut.err;
}

TEST_F(CampaignCliTest, TheGeneratedDoubleCodeGivesTheInterpretersResults) {
  const std::string spec = std::string("campaign --spec ") + kTiny + " -q -j 2";
  ASSERT_EQ(Anfis(spec + " -o " + Path("host.jsonl")).exit_code, 0);
  const CliOutcome gen = Anfis(spec + " --generated double -o " + Path("gen.jsonl"));
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  EXPECT_NE(ReadFile(Path("gen.jsonl")).find("\"fdi_code\":\"generated double\""),
            std::string::npos);
  EXPECT_EQ(Records(ReadFile(Path("gen.jsonl"))), Records(ReadFile(Path("host.jsonl"))));
  const CliOutcome f = Anfis(spec + " --generated float -o " + Path("float.jsonl"));
  EXPECT_EQ(f.exit_code, 0) << f.err;
}

// --fdi runs another configuration under the same spec (here the free-run variant, docs/fdi.md):
// the results say so, and its generated double code still gives the interpreter's records.
TEST_F(CampaignCliTest, AnotherFdiConfigurationRunsAndItsGeneratedCodeAgrees) {
  const std::string spec =
      std::string("campaign --spec ") + kTiny + " -q -j 2 --fdi models/fdi-variants/free-run.json";
  const CliOutcome host = Anfis(spec + " -o " + Path("host.jsonl"));
  ASSERT_EQ(host.exit_code, 0) << host.err;
  const std::string text = ReadFile(Path("host.jsonl"));
  EXPECT_NE(text.find("--fdi models/fdi-variants/free-run.json"), std::string::npos);
  ASSERT_EQ(
      Anfis(std::string("campaign --spec ") + kTiny + " -q -j 2 -o " + Path("d.jsonl")).exit_code,
      0);
  EXPECT_NE(Records(text), Records(ReadFile(Path("d.jsonl"))));  // another FDI, other records
  const CliOutcome gen = Anfis(spec + " --generated double -o " + Path("gen.jsonl"));
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  EXPECT_EQ(Records(ReadFile(Path("gen.jsonl"))), Records(text));
  const CliOutcome missing = Anfis(std::string("campaign --spec ") + kTiny + " --fdi " +
                                   Path("none.json") + " -o " + Path("x.jsonl"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
}

TEST_F(CampaignCliTest, TheWorstCaseSearchWritesScenariosDeterministically) {
  const std::string run = std::string("campaign --spec ") + kTiny +
                          " -q -j 2 --worst --worst-evaluations 6 --worst-starts 1 --worst-dir ";
  const CliOutcome a = Anfis(run + Path("a") + " --report " + Path("a.md"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(Anfis(run + Path("b")).exit_code, 0);
  for (const char* target :
       {"stuck_at_minimum", "stuck_at_maximum", "stuck_at_last_position", "controller_failure",
        "sensor_bias", "sensor_stuck", "sensor_drift", "fault_free"}) {
    const std::string name = std::string("worst-") + target + ".json";
    const std::string text = ReadFile(Path("a/" + name));
    EXPECT_NE(text.find("Worst case found by"), std::string::npos) << name;
    EXPECT_EQ(text, ReadFile(Path("b/" + name))) << name;
    EXPECT_NE(ReadFile(Path("a.md")).find(std::string("| ") + target + " |"), std::string::npos);
  }
  const CliOutcome sim =
      Anfis("simulate -q " + Path("a/worst-fault_free.json") + " -o " + Path("t.csv"));
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  const CliOutcome no_dir = Anfis(std::string("campaign --spec ") + kTiny + " --worst");
  EXPECT_EQ(no_dir.exit_code, 1);
  EXPECT_NE(no_dir.err.find("--worst-dir"), std::string::npos) << no_dir.err;
}

TEST_F(CampaignCliTest, AFailedCriterionExitsOneAfterWritingTheReport) {
  // The tiny spec with absolute paths (it lives in the scratch folder) and a bound no FDI meets.
  std::string text = ReadFile(kTiny);
  for (const char* key :
       {"models/observers", "models/fdi.json", "models/scenarios/fdi/fdi-no-fault.json"}) {
    const std::string relative = std::string("../../../") + key;
    text.replace(text.find(relative), relative.size(), std::filesystem::absolute(key).string());
  }
  const std::string end = text.substr(text.rfind('}'));
  text =
      text.substr(0, text.rfind('}')) +
      ",\n  \"criteria\": {\"classes\": {\"stuck_at_maximum\": {\"max_p95_alarm_delay_s\": 0}}}\n" +
      end;
  WriteFileAtomically(Path("strict.json"), text);
  const CliOutcome o = Anfis("campaign --spec " + Path("strict.json") + " -q --junit " +
                             Path("j.xml") + " --report " + Path("r.md"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("1 campaign criterion(s) failed"), std::string::npos) << o.err;
  const std::string junit = ReadFile(Path("j.xml"));
  EXPECT_NE(junit.find("failures=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("stuck_at_maximum: p95 alarm delay &lt;= 0 s"), std::string::npos) << junit;
  EXPECT_NE(ReadFile(Path("r.md")).find("FAIL stuck_at_maximum"), std::string::npos);
}

TEST_F(CampaignCliTest, BadInputSaysWhereAndWhat) {
  WriteFileAtomically(Path("bad.json"), "{\"schema\": \"anfis.campaign/1\", \"models\": 3}\n");
  CliOutcome o = Anfis("campaign --spec " + Path("bad.json"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("bad.json: /models"), std::string::npos) << o.err;
  o = Anfis(std::string("campaign --spec ") + kTiny + " --shard 3/3 -o " + Path("x.jsonl"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("--shard"), std::string::npos) << o.err;
  o = Anfis(std::string("campaign --spec ") + kTiny + " --shard 0/2 --report " + Path("r.md"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("merge"), std::string::npos) << o.err;
  o = Anfis(std::string("campaign --spec ") + kTiny + " --report " + Path("no/such/r.md"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("--report"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace anfis
