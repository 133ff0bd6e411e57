// The strict CSV log reader and the deterministic writer (core/include/anfis/core/log/log.h).
#include "anfis/core/log/log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/random.h"

namespace anfis {
namespace {

const char kHeader[] = "t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm\n";

// The Error that parsing `text` as "f.csv" throws; fails the test when it parses.
Error ParseError(const std::string& text, const LogReadOptions& options = {}) {
  try {
    ParseLogCsv(text, "f.csv", options);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "parsed without error:\n" << text;
  return Error("", "");
}

void ExpectError(const std::string& text, const std::string& where, const std::string& word,
                 const LogReadOptions& options = {}) {
  const Error e = ParseError(text, options);
  EXPECT_EQ(e.where(), where) << e.what();
  EXPECT_NE(e.what_only().find(word), std::string::npos) << e.what();
  // The composed message carries the place too, for the CLI's "error: ..." line.
  EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
}

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(ANFIS_BINARY_DIR) / "test_tmp" / "log";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(LogRead, ParsesRigColumnsAndExtraColumns) {
  const Log log = ParseLogCsv(
      "t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm,h1_true_cm\n"
      "0,10,0,1.5,2.25,-0.5,1.5\n"
      "0.5,100,20.5,1e1,2E-1,3,10\n",
      "f.csv");
  ASSERT_EQ(log.columns.size(), 7u);
  EXPECT_EQ(log.columns[6], "h1_true_cm");
  ASSERT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.Column("t_s")[1], 0.5);
  EXPECT_EQ(log.Column("u1_pct")[1], 100.0);
  EXPECT_EQ(log.Column("h1_cm")[1], 10.0);
  EXPECT_EQ(log.Column("h2_cm")[1], 0.2);
  EXPECT_EQ(log.Column("h3_cm")[0], -0.5);
  EXPECT_EQ(log.SampleTime(), 0.5);
  EXPECT_EQ(log.IndexOf("h1_true_cm"), 6);
  EXPECT_EQ(log.IndexOf("nope"), -1);
}

TEST(LogRead, ColumnOrderIsFreeAfterTime) {
  const Log log = ParseLogCsv(
      "t_s,h3_cm,h2_cm,h1_cm,u2_pct,u1_pct\n"
      "0,3,2,1,0,50\n"
      "1,3,2,1,0,50\n",
      "f.csv");
  EXPECT_EQ(log.Column("h3_cm")[0], 3.0);
  EXPECT_EQ(log.Column("u1_pct")[1], 50.0);
}

TEST(LogRead, CommentAndBlankLinesAreSkippedButCounted) {
  const std::string text = std::string("# made by hand\n\n  # indented comment\n") + kHeader +
                           "0,1,2,3,4,5\n"
                           "# a comment between rows\n"
                           "\n"
                           "1,1,2,3,4,5\n"
                           "2,1,2,3,4,x\n";
  // Line 9 holds the bad cell: the comment and blank lines count in the line number.
  ExpectError(text, "f.csv:9:11", "not a number");
  const std::string good = text.substr(0, text.rfind("2,1,2"));
  const Log log = ParseLogCsv(good, "f.csv");
  EXPECT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.Column("t_s")[1], 1.0);
}

TEST(LogRead, CrlfLineEndsReadLikeLf) {
  const std::string lf = std::string(kHeader) + "0,1,2,3,4,5\n1,1.5,2,3,4,5\n";
  std::string crlf;
  for (char c : lf) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const Log a = ParseLogCsv(lf, "f.csv");
  const Log b = ParseLogCsv(crlf, "f.csv");
  EXPECT_EQ(a.columns, b.columns);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(b.columns.back(), "h3_cm");  // no stray '\r' in the last name
  // Positions are the same with CRLF.
  ExpectError(crlf + "2,1,2,3,4,bad\r\n", "f.csv:4:11", "not a number");
}

TEST(LogRead, ByteOrderMarkAndMissingFinalNewlineAreAccepted) {
  const Log log =
      ParseLogCsv(std::string("\xEF\xBB\xBF") + kHeader + "0,1,2,3,4,5\n1,1,2,3,4,5", "f.csv");
  EXPECT_EQ(log.columns[0], "t_s");
  EXPECT_EQ(log.rows(), 2u);
}

TEST(LogRead, BlanksAroundCellsAreIgnoredAndPositionsPointAtTheText) {
  const Log log = ParseLogCsv(
      " t_s , u1_pct,u2_pct,h1_cm,h2_cm,h3_cm\n"
      "0 ,\t1, 2,3,4,5\n"
      "1,1,2,3,4,5\n",
      "f.csv");
  EXPECT_EQ(log.columns[0], "t_s");
  EXPECT_EQ(log.columns[1], "u1_pct");
  EXPECT_EQ(log.Column("u1_pct")[0], 1.0);
  // "1,   abc,...": the cell's text starts at character 6.
  ExpectError(std::string(kHeader) + "0,1,2,3,4,5\n1,   abc,2,3,4,5\n", "f.csv:3:6",
              "\"abc\" in column 2 \"u1_pct\" is not a number");
}

TEST(LogRead, NonNumericCells) {
  const std::string head = std::string(kHeader) + "0,1,2,3,4,5\n";
  ExpectError(head + "1,1,2,3,4cm,5\n", "f.csv:3:9", "column 5 \"h2_cm\" is not a number");
  ExpectError(head + "1,1,2,3,0x10,5\n", "f.csv:3:9", "not a number");
  ExpectError(head + "1,1,2,\"3\",4,5\n", "f.csv:3:7", "not a number");
  ExpectError(head + "1,1,2,3,4,5 6\n", "f.csv:3:11", "not a number");
  ExpectError(head + "1,+-1,2,3,4,5\n", "f.csv:3:3", "not a number");
  ExpectError(head + "1,1,2,.,4,5\n", "f.csv:3:7", "not a number");
  ExpectError(head + "1,1,2,3,4,1,5e\n", "f.csv:3:13", "cells");  // also too many cells
}

TEST(LogRead, ExplicitPlusSignIsANumber) {
  const Log log = ParseLogCsv(std::string(kHeader) + "0,+1.5,2,3,4,5\n1,1,2,3,4,5\n", "f.csv");
  EXPECT_EQ(log.Column("u1_pct")[0], 1.5);
}

TEST(LogRead, NanAndInfinityAreRejected) {
  const std::string head = std::string(kHeader) + "0,1,2,3,4,5\n";
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "Infinity", "+inf"}) {
    SCOPED_TRACE(bad);
    ExpectError(head + "1,1,2," + bad + ",4,5\n", "f.csv:3:7",
                "in column 4 \"h1_cm\" is not finite");
  }
  // Out of the double range: would read as infinity (or flush to zero).
  ExpectError(head + "1,1,2,1e999,4,5\n", "f.csv:3:7", "range");
  ExpectError(head + "1,1,2,-1e-999,4,5\n", "f.csv:3:7", "range");
}

TEST(LogRead, EmptyCells) {
  const std::string head = std::string(kHeader) + "0,1,2,3,4,5\n";
  ExpectError(head + "1,1,,3,4,5\n", "f.csv:3:5", "empty cell in column 3 \"u2_pct\"");
  ExpectError(head + "1,1,2,3,4,  \n", "f.csv:3:11", "empty cell in column 6 \"h3_cm\"");
}

TEST(LogRead, MissingColumn) {
  // Missing columns are reported on the header line, just past its end.
  ExpectError("t_s,u1_pct,u2_pct,h1_cm,h2_cm\n0,1,2,3,4\n1,1,2,3,4\n", "f.csv:1:30",
              "missing column \"h3_cm\"");
  ExpectError("# c\nt_s,u1_pct,h1_cm,h2_cm,h3_cm\n0,1,3,4,5\n", "f.csv:2:29",
              "missing column \"u2_pct\"");
  // With other required columns.
  LogReadOptions options;
  options.required_columns = {"t_s", "q_cm3_s"};
  ExpectError(std::string(kHeader) + "0,1,2,3,4,5\n1,1,2,3,4,5\n", "f.csv:1:36",
              "missing column \"q_cm3_s\"", options);
  options.required_columns = {};
  const Log log = ParseLogCsv("t_s,x\n0,1\n1,2\n", "f.csv", options);
  EXPECT_EQ(log.Column("x")[1], 2.0);
}

TEST(LogRead, FirstColumnMustBeTime) {
  ExpectError("u1_pct,t_s,u2_pct,h1_cm,h2_cm,h3_cm\n1,0,2,3,4,5\n", "f.csv:1:1",
              "first column must be \"t_s\"");
}

TEST(LogRead, DuplicateAndEmptyColumnNames) {
  ExpectError("t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm,h1_cm\n0,1,2,3,4,5,6\n", "f.csv:1:37",
              "duplicate column \"h1_cm\"");
  ExpectError("t_s,u1_pct,,u2_pct,h1_cm,h2_cm,h3_cm\n", "f.csv:1:12", "empty column name");
  ExpectError("t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm,\n", "f.csv:1:37", "empty column name");
}

TEST(LogRead, WrongNumberOfCells) {
  const std::string head = std::string(kHeader) + "0,1,2,3,4,5\n";
  // Too many: points at the first extra cell.
  ExpectError(head + "1,1,2,3,4,5,6\n", "f.csv:3:13", "expected 6 cells, found 7");
  ExpectError(head + "1,1,2,3,4,5,\n", "f.csv:3:13", "expected 6 cells, found 7");
  // Too few: points just past the end of the line and names the first missing column.
  const Error e = ParseError(head + "1,1,2,3,4\n");
  EXPECT_EQ(e.where(), "f.csv:3:10");
  EXPECT_NE(e.what_only().find("expected 6 cells, found 5"), std::string::npos) << e.what();
  EXPECT_NE(e.what_only().find("\"h3_cm\""), std::string::npos) << e.what();
}

TEST(LogRead, TimeMustIncrease) {
  const std::string head = std::string(kHeader) + "0,1,2,3,4,5\n1,1,2,3,4,5\n";
  ExpectError(head + "1,1,2,3,4,5\n", "f.csv:4:1", "does not increase");
  ExpectError(head + "0.5,1,2,3,4,5\n", "f.csv:4:1", "does not increase");
  ExpectError(std::string(kHeader) + "5,1,2,3,4,5\n4,1,2,3,4,5\n", "f.csv:3:1",
              "does not increase");
  // Irregular time does not excuse time running backwards.
  LogReadOptions irregular;
  irregular.allow_irregular_time = true;
  ExpectError(head + "0.5,1,2,3,4,5\n", "f.csv:4:1", "does not increase", irregular);
}

TEST(LogRead, TimeMustBeRegular) {
  const std::string head = std::string(kHeader) + "0,1,2,3,4,5\n1,1,2,3,4,5\n2,1,2,3,4,5\n";
  ExpectError(head + "3.5,1,2,3,4,5\n", "f.csv:5:1", "irregular time");
  // A slow drift is caught too: each row is checked against t0 + k dt, not the previous row.
  ExpectError(head + "3.0000009,1,2,3,4,5\n4.0000018,1,2,3,4,5\n", "f.csv:6:1", "irregular time");
  LogReadOptions irregular;
  irregular.allow_irregular_time = true;
  const Log log = ParseLogCsv(head + "3.5,1,2,3,4,5\n7,1,2,3,4,5\n", "f.csv", irregular);
  EXPECT_EQ(log.Column("t_s").back(), 7.0);
}

TEST(LogRead, DecimalTimeStepsWithinRoundingAreRegular) {
  // t_k = k / 10 written in shortest form (0.30000000000000004 is not what k * 0.1 gives, but
  // 0.3 is what a logger writes): within the tolerance over 20000 rows.
  std::string text = kHeader;
  for (int k = 0; k < 20000; ++k) {
    text += std::to_string(k / 10) + "." + std::to_string(k % 10) + ",1,2,3,4,5\n";
  }
  const Log log = ParseLogCsv(text, "f.csv");
  EXPECT_EQ(log.rows(), 20000u);
  EXPECT_EQ(log.SampleTime(), 0.1);
}

TEST(LogRead, EmptyFilesAndTooFewRows) {
  ExpectError("", "f.csv:1:1", "empty file");
  ExpectError("\n\n   \n", "f.csv:3:1", "empty file");
  ExpectError("# only a comment\r\n", "f.csv:1:1", "empty file");
  ExpectError(kHeader, "f.csv:1:1", "only 0 data rows");
  ExpectError(std::string(kHeader) + "0,1,2,3,4,5\n", "f.csv:2:1", "only 1 data rows");
  LogReadOptions one;
  one.min_rows = 1;
  EXPECT_EQ(ParseLogCsv(std::string(kHeader) + "0,1,2,3,4,5\n", "f.csv", one).rows(), 1u);
}

TEST(LogRead, InvalidOptionsAreRejected) {
  LogReadOptions options;
  options.time_step_tolerance = -1;
  EXPECT_THROW(ParseLogCsv(std::string(kHeader) + "0,1,2,3,4,5\n1,1,2,3,4,5\n", "f", options),
               Error);
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("time_step_tolerance"), std::string::npos);
  EXPECT_TRUE(LogReadOptions{}.IsValid(&error));
}

TEST(LogRead, GarbageNeverCrashes) {
  // Random mutations of a valid log: every outcome is a log or an anfis::Error.
  const std::string base =
      std::string("# c\n") + kHeader + "0,1,2,3,4,5\n1,1,2,3,4,5\n2,1.5e1,-2,3,4,5\n";
  const char alphabet[] = "0123456789.,-+eE#\r\n \tnaix\"";
  Random random(7);
  int errors = 0, parsed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = static_cast<int>(random.UniformInt(1, 4));
    for (int e = 0; e < edits; ++e) {
      const size_t at =
          static_cast<size_t>(random.UniformInt(0, static_cast<int64_t>(text.size()) - 1));
      const char c = alphabet[random.UniformInt(0, sizeof alphabet - 2)];
      switch (random.UniformInt(0, 2)) {
        case 0:
          text[at] = c;
          break;
        case 1:
          text.insert(at, 1, c);
          break;
        default:
          text.erase(at, 1);
      }
    }
    try {
      const Log log = ParseLogCsv(text, "g.csv");
      std::string why;
      EXPECT_TRUE(log.IsValid(&why)) << why;
      ++parsed;
    } catch (const Error& e) {
      EXPECT_EQ(e.where().rfind("g.csv:", 0), 0u) << e.what();
      ++errors;
    }
  }
  EXPECT_GT(errors, 0);
  EXPECT_GT(parsed, 0);
}

TEST(LogRead, MissingFileNamesThePath) {
  try {
    ReadLogCsv(TempPath("does_not_exist.csv"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), TempPath("does_not_exist.csv"));
  }
}

TEST(LogWrite, ShortestRoundTripIsBitIdentical) {
  Log log;
  for (const char* name : {"t_s", "u1_pct", "u2_pct", "h1_cm", "h2_cm", "h3_cm", "x"}) {
    log.AddColumn(name);
  }
  const std::vector<double> specials = {0.1,
                                        1.0 / 3.0,
                                        -0.0,
                                        5e-324,
                                        2.2250738585072014e-308,
                                        std::numeric_limits<double>::max(),
                                        -std::numeric_limits<double>::max(),
                                        123456789.12345679,
                                        M_PI,
                                        std::nextafter(1.0, 2.0),
                                        1e23};
  Random random(42);
  const size_t rows = 400;
  for (size_t r = 0; r < rows; ++r) {
    log.values[0].push_back(static_cast<double>(r) * 0.25);
    for (size_t c = 1; c < log.columns.size(); ++c) {
      double v;
      if (r < specials.size()) {
        v = specials[(r + c) % specials.size()];
      } else {
        // Random bit patterns: every exponent and mantissa, skipping NaN and Inf.
        do {
          const std::uint64_t bits = random.NextU64();
          std::memcpy(&v, &bits, sizeof v);
        } while (!std::isfinite(v));
      }
      log.values[c].push_back(v);
    }
  }
  const std::string text = FormatLogCsv(log);
  const Log back = ParseLogCsv(text, "round.csv");
  ASSERT_EQ(back.columns, log.columns);
  ASSERT_EQ(back.rows(), rows);
  for (size_t c = 0; c < log.columns.size(); ++c) {
    for (size_t r = 0; r < rows; ++r) {
      ASSERT_EQ(Bits(back.values[c][r]), Bits(log.values[c][r]))
          << log.columns[c] << " row " << r << ": " << log.values[c][r];
    }
  }
  // Writing what was read gives the same bytes.
  EXPECT_EQ(FormatLogCsv(back), text);
}

TEST(LogWrite, ShortestFormIsShort) {
  Log log;
  log.AddColumn("t_s");
  log.AddColumn("x");
  log.values[0] = {0, 1};
  log.values[1] = {0.1, 100};
  EXPECT_EQ(FormatLogCsv(log), "t_s,x\n0,0.1\n1,100\n");
}

TEST(LogWrite, FixedDecimals) {
  Log log;
  log.AddColumn("t_s");
  log.AddColumn("x");
  log.values[0] = {0, 1, 2, 3, 4, 5};
  log.values[1] = {1.23456, -0.00004, 2.5, -1.00005e3, 1e6, 0.99999};
  LogWriteOptions options;
  options.decimals = 4;
  // Rounded by hand; a value that rounds to zero has no minus sign.
  EXPECT_EQ(FormatLogCsv(log, options),
            "t_s,x\n"
            "0.0000,1.2346\n"
            "1.0000,0.0000\n"
            "2.0000,2.5000\n"
            "3.0000,-1000.0500\n"
            "4.0000,1000000.0000\n"
            "5.0000,1.0000\n");
  options.decimals = 0;
  EXPECT_EQ(FormatLogCsv(log, options).substr(0, 9), "t_s,x\n0,1");
  // Read back: every value within half a unit of the last decimal.
  options.decimals = 4;
  const Log back = ParseLogCsv(FormatLogCsv(log, options), "f.csv", LogReadOptions{{}, 1e-6});
  for (size_t r = 0; r < log.rows(); ++r) {
    EXPECT_NEAR(back.values[1][r], log.values[1][r], 0.5e-4 + 1e-12);
  }
}

TEST(LogWrite, InvalidLogsAreNotWritten) {
  Log log;
  log.AddColumn("t_s");
  log.AddColumn("x");
  log.values[0] = {0, 1};
  log.values[1] = {0, std::nan("")};
  EXPECT_THROW(FormatLogCsv(log), Error);
  log.values[1] = {0, std::numeric_limits<double>::infinity()};
  EXPECT_THROW(FormatLogCsv(log), Error);
  log.values[1] = {0};  // ragged
  std::string error;
  EXPECT_FALSE(log.IsValid(&error));
  EXPECT_NE(error.find("rows"), std::string::npos);
  EXPECT_THROW(FormatLogCsv(log), Error);
  log.values[1] = {0, 1};
  EXPECT_TRUE(log.IsValid(&error)) << error;
  LogWriteOptions options;
  options.decimals = 18;
  EXPECT_THROW(FormatLogCsv(log, options), Error);
  log.columns[1] = "a,b";
  EXPECT_THROW(FormatLogCsv(log), Error);
  log.columns[1] = "t_s";
  EXPECT_THROW(FormatLogCsv(log), Error);
}

TEST(LogApi, ColumnsByName) {
  Log log;
  EXPECT_EQ(log.rows(), 0u);
  EXPECT_EQ(log.SampleTime(), 0.0);
  EXPECT_EQ(log.AddColumn("t_s"), 0);
  log.values[0] = {10, 10.5, 11};
  EXPECT_EQ(log.AddColumn("h1_cm"), 1);
  EXPECT_EQ(log.values[1].size(), 3u);  // filled with zeros to the log's length
  EXPECT_EQ(log.SampleTime(), 0.5);
  EXPECT_THROW(log.AddColumn("h1_cm"), Error);
  EXPECT_THROW(log.AddColumn(""), Error);
  EXPECT_THROW(log.AddColumn(" padded"), Error);
  EXPECT_THROW(log.AddColumn("#x"), Error);
  EXPECT_THROW(log.AddColumn("a\nb"), Error);
  log.MutableColumn("h1_cm")[2] = 4.0;
  EXPECT_EQ(log.Column("h1_cm")[2], 4.0);
  try {
    log.Column("h9_cm");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.what_only().find("h9_cm"), std::string::npos);
  }
}

TEST(LogFile, WriteIsAtomicAndReadsBack) {
  Log log;
  for (const std::string& name : RigLogColumns()) log.AddColumn(name);
  for (int r = 0; r < 5; ++r) {
    for (size_t c = 0; c < log.columns.size(); ++c) {
      log.values[c].push_back(c == 0 ? r : 0.5 * r + static_cast<double>(c));
    }
  }
  const std::string path = TempPath("write_read.csv");
  WriteLogCsv(path, log);
  const Log back = ReadLogCsv(path);
  EXPECT_EQ(back.values, log.values);
  // A log that cannot be formatted leaves the old file as it was.
  const std::string before = ReadFile(path);
  Log bad = log;
  bad.values[2][1] = std::nan("");
  EXPECT_THROW(WriteLogCsv(path, bad), Error);
  EXPECT_EQ(ReadFile(path), before);
  // A folder that does not exist: an Error naming the path, no crash.
  EXPECT_THROW(WriteLogCsv(TempPath("no_such_dir/x.csv"), log), Error);
}

TEST(LogFile, SidecarPath) {
  EXPECT_EQ(SidecarPath("data/train_1.csv"), "data/train_1.json");
  EXPECT_EQ(SidecarPath("log.txt"), "log.txt.json");
  EXPECT_EQ(SidecarPath(".csv"), ".csv.json");
}

}  // namespace
}  // namespace anfis
