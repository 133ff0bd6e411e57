// The JSON sidecar of rig logs (core/include/anfis/core/log/log_sidecar.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "anfis/core/log/log_sidecar.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/version.h"

namespace anfis {
namespace {

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(ANFIS_BINARY_DIR) / "test_tmp" / "sidecar";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// A rig log at 0.5 s with one extra column.
Log SmallLog() {
  Log log;
  for (const std::string& name : RigLogColumns()) log.AddColumn(name);
  log.AddColumn("h1_true_cm");
  for (int r = 0; r < 4; ++r) {
    for (size_t c = 0; c < log.columns.size(); ++c) {
      log.values[c].push_back(c == 0 ? 0.5 * r : 10.0 * static_cast<double>(c) + r);
    }
  }
  return log;
}

LogSidecar FullSidecar() {
  LogSidecar s = MakeLogSidecar(SmallLog(), "simulator", "a test log");
  s.seed = 42;
  // Keys in sorted order: a parsed document keeps no insertion order (nlohmann::json).
  s.plant_parameters = {{"k1_cm3_per_pct_s", 1.362}, {"schema", "anfis.plant/1"}};
  s.generator = {{"hold_min_s", 10.0}, {"levels", {0, 50, 100}}};
  return s;
}

// A valid sidecar document with one member replaced (or removed when `value` is "").
std::string SidecarText(const std::string& key, const std::string& value) {
  nlohmann::json j = nlohmann::json::parse(FormatLogSidecar(FullSidecar()));
  if (value.empty()) {
    j.erase(key);
  } else {
    j[key] = nlohmann::json::parse(value);
  }
  return j.dump(2);
}

template <typename F>
void ExpectError(F f, const std::string& where, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no error (expected " << where << ")";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(e.what_only().find(word), std::string::npos) << e.what();
  }
}

void ExpectParseError(const std::string& text, const std::string& where, const std::string& word) {
  ExpectError([&] { ParseLogSidecar(JsonCursor::Parse(text, "s.json")); }, where, word);
}

TEST(Sidecar, MakeFillsVersionSampleTimeAndUnits) {
  const LogSidecar s = MakeLogSidecar(SmallLog(), "rig", "bench run");
  EXPECT_EQ(s.tool_version, Version());
  EXPECT_EQ(s.sample_time_s, 0.5);
  EXPECT_EQ(s.source, "rig");
  EXPECT_EQ(s.units.at("t_s"), "s");
  EXPECT_EQ(s.units.at("u2_pct"), "%");
  EXPECT_EQ(s.units.at("h3_cm"), "cm");
  EXPECT_EQ(s.units.at("h1_true_cm"), "cm");
  EXPECT_EQ(s.units.size(), 7u);
  EXPECT_FALSE(s.seed.has_value());
  EXPECT_TRUE(s.plant_parameters.is_null());
  std::string error;
  EXPECT_TRUE(s.IsValid(&error)) << error;
}

TEST(Sidecar, UnitsFromColumnSuffixes) {
  EXPECT_EQ(UnitOfColumn("t_s"), "s");
  EXPECT_EQ(UnitOfColumn("u1_pct"), "%");
  EXPECT_EQ(UnitOfColumn("h2_true_cm"), "cm");
  EXPECT_EQ(UnitOfColumn("q12_cm3_s"), "cm^3/s");
  EXPECT_EQ(UnitOfColumn("u1_loop_ma"), "mA");
  EXPECT_EQ(UnitOfColumn("fault"), "");
  EXPECT_EQ(UnitOfColumn("_s"), "");  // a bare suffix is not a name
}

TEST(Sidecar, RoundTripIsExactAndDeterministic) {
  const LogSidecar s = FullSidecar();
  const std::string text = FormatLogSidecar(s);
  const LogSidecar back = ParseLogSidecar(JsonCursor::Parse(text, "s.json"));
  EXPECT_EQ(back.source, s.source);
  EXPECT_EQ(back.description, s.description);
  EXPECT_EQ(back.sample_time_s, s.sample_time_s);
  EXPECT_EQ(back.units, s.units);
  ASSERT_TRUE(back.seed.has_value());
  EXPECT_EQ(*back.seed, 42u);
  EXPECT_EQ(back.tool_version, s.tool_version);
  EXPECT_EQ(back.plant_parameters["k1_cm3_per_pct_s"].get<double>(), 1.362);
  EXPECT_EQ(back.generator["levels"][2].get<int>(), 100);
  // The opaque members were built with sorted keys, so the bytes round-trip too.
  EXPECT_EQ(FormatLogSidecar(back), text);
  EXPECT_EQ(FormatLogSidecar(s), text);
  EXPECT_EQ(text.rfind("{\n  \"schema\": \"anfis.log/1\",\n  \"source\": \"simulator\",", 0), 0u)
      << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(Sidecar, LargestSeedRoundTrips) {
  LogSidecar s = FullSidecar();
  s.seed = std::numeric_limits<std::uint64_t>::max();
  const LogSidecar back = ParseLogSidecar(JsonCursor::Parse(FormatLogSidecar(s), "s.json"));
  EXPECT_EQ(*back.seed, std::numeric_limits<std::uint64_t>::max());
}

TEST(Sidecar, OptionalMembersMayBeAbsent) {
  LogSidecar s = MakeLogSidecar(SmallLog(), "rig", "");
  const std::string text = FormatLogSidecar(s);
  EXPECT_EQ(text.find("seed"), std::string::npos);
  EXPECT_EQ(text.find("plant_parameters"), std::string::npos);
  const LogSidecar back = ParseLogSidecar(
      JsonCursor::Parse(SidecarText("description", ""), "s.json"));  // no description either
  EXPECT_EQ(back.description, "");
}

TEST(Sidecar, InvalidFieldsNameTheirJsonPath) {
  ExpectParseError(SidecarText("schema", R"("anfis.log/2")"), "s.json: /schema",
                   "unsupported schema");
  ExpectParseError(SidecarText("schema", ""), "s.json: /schema", "missing");
  ExpectParseError(SidecarText("extra", "1"), "s.json: /extra", "unknown field");
  ExpectParseError(SidecarText("source", R"("lab")"), "s.json: /source", "not one of");
  ExpectParseError(SidecarText("sample_time_s", "0"), "s.json: /sample_time_s", "> 0");
  ExpectParseError(SidecarText("sample_time_s", R"("1")"), "s.json: /sample_time_s",
                   "expected a number");
  ExpectParseError(SidecarText("units", "[]"), "s.json: /units", "expected an object");
  ExpectParseError(SidecarText("units", R"({"h1_cm": "mm"})"), "s.json: /units/h1_cm",
                   "must be \"cm\"");
  ExpectParseError(SidecarText("units", R"({"u1_pct": 1})"), "s.json: /units/u1_pct",
                   "expected a string");
  ExpectParseError(SidecarText("units", R"({"x": ""})"), "s.json: /units/x", "empty unit");
  ExpectParseError(SidecarText("seed", "-1"), "s.json: /seed", "non-negative integer");
  ExpectParseError(SidecarText("seed", "1.5"), "s.json: /seed", "non-negative integer");
  ExpectParseError(SidecarText("seed", R"("7")"), "s.json: /seed", "non-negative integer");
  ExpectParseError(SidecarText("tool_version", ""), "s.json: /tool_version", "missing");
  ExpectParseError(SidecarText("tool_version", R"("")"), "s.json: /tool_version", "empty");
  ExpectParseError(SidecarText("plant_parameters", "[1]"), "s.json: /plant_parameters",
                   "expected an object");
  ExpectParseError(SidecarText("generator", "3"), "s.json: /generator", "expected an object");
  ExpectParseError("[]", "s.json: (root)", "expected an object");
}

TEST(Sidecar, InvalidSidecarsAreNotWritten) {
  LogSidecar s = FullSidecar();
  s.source = "lab";
  EXPECT_THROW(FormatLogSidecar(s), Error);
  s = FullSidecar();
  s.sample_time_s = std::nan("");
  EXPECT_THROW(FormatLogSidecar(s), Error);
  s = FullSidecar();
  s.units["h2_cm"] = "m";
  EXPECT_THROW(FormatLogSidecar(s), Error);
  s = FullSidecar();
  s.generator["bad"] = std::numeric_limits<double>::infinity();  // would be written as null
  EXPECT_THROW(FormatLogSidecar(s), Error);
  s = FullSidecar();
  s.plant_parameters = 3;
  std::string error;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("plant_parameters"), std::string::npos);
}

TEST(Sidecar, ReadLogWithSidecarChecksAgreement) {
  const std::string csv = TempPath("pair.csv");
  WriteLogWithSidecar(csv, SmallLog(), FullSidecar());
  const LogWithSidecar pair = ReadLogWithSidecar(csv);
  EXPECT_EQ(pair.log.values, SmallLog().values);
  EXPECT_EQ(*pair.sidecar.seed, 42u);
  EXPECT_EQ(ReadFile(TempPath("pair.json")), FormatLogSidecar(FullSidecar()));

  // Sample time disagreeing with the time column.
  LogSidecar s = FullSidecar();
  s.sample_time_s = 1.0;
  WriteLogSidecar(TempPath("pair.json"), s);
  ExpectError([&] { ReadLogWithSidecar(csv); }, TempPath("pair.json") + ": /sample_time_s",
              "disagrees with the log's time step 0.5 s");
  // A unit for a column the CSV does not have.
  s = FullSidecar();
  s.units["h9_cm"] = "cm";
  WriteLogSidecar(TempPath("pair.json"), s);
  ExpectError([&] { ReadLogWithSidecar(csv); }, TempPath("pair.json") + ": /units/h9_cm",
              "no column \"h9_cm\"");
  // A rig column without a unit.
  s = FullSidecar();
  s.units.erase("u2_pct");
  WriteLogSidecar(TempPath("pair.json"), s);
  ExpectError([&] { ReadLogWithSidecar(csv); }, TempPath("pair.json") + ": /units", "\"u2_pct\"");
  // An extra column may go without a unit.
  s = FullSidecar();
  s.units.erase("h1_true_cm");
  WriteLogSidecar(TempPath("pair.json"), s);
  EXPECT_NO_THROW(ReadLogWithSidecar(csv));
}

TEST(Sidecar, ReadLogWithSidecarReportsFileProblems) {
  const std::string csv = TempPath("lonely.csv");
  WriteLogCsv(csv, SmallLog());
  std::filesystem::remove(TempPath("lonely.json"));
  ExpectError([&] { ReadLogWithSidecar(csv); }, TempPath("lonely.json"), "cannot open");
  WriteFileAtomically(TempPath("lonely.json"), "{\n  \"schema\": \"anfis.log/1\",\n  oops\n}\n");
  try {
    ReadLogWithSidecar(csv);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().rfind(TempPath("lonely.json") + ":3:", 0), 0u) << e.what();
    EXPECT_NE(e.what_only().find("invalid JSON"), std::string::npos) << e.what();
  }
  // CSV errors come first, with the CSV's own place.
  WriteFileAtomically(csv, "t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm\n0,1,2,3,4,5\n1,1,2,3,4,?\n");
  ExpectError([&] { ReadLogWithSidecar(csv); }, csv + ":3:11", "not a number");
}

TEST(Sidecar, WriteRefusesADisagreeingPair) {
  const std::string csv = TempPath("refused.csv");
  std::filesystem::remove(csv);
  std::filesystem::remove(TempPath("refused.json"));
  LogSidecar s = FullSidecar();
  s.sample_time_s = 2.0;
  EXPECT_THROW(WriteLogWithSidecar(csv, SmallLog(), s), Error);
  EXPECT_FALSE(std::filesystem::exists(csv));
  EXPECT_FALSE(std::filesystem::exists(TempPath("refused.json")));
}

}  // namespace
}  // namespace anfis
