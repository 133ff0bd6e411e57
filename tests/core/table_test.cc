// Numeric tables (core/log/table.h): separator and header detection, comments, strict errors with
// file:line:column, the CSV round trip, Jang's Mackey-Glass files, and static data sets.
#include "anfis/core/log/table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "anfis/core/util/error.h"

namespace anfis {
namespace {

// The Error's where() for a text that must fail, or "" when it parses.
std::string FailureWhere(const std::string& text, std::string* what = nullptr) {
  try {
    ParseTable(text, "t.txt");
  } catch (const Error& e) {
    if (what) *what = e.what_only();
    return e.where();
  }
  return "";
}

TEST(Table, WhitespaceWithoutHeaderNamesColumnsC1ToCn) {
  const Table t = ParseTable("  1   2.5\t-3\n4 5e-1 +6\n", "t.txt");
  EXPECT_FALSE(t.has_header);
  ASSERT_EQ(t.columns, (std::vector<std::string>{"c1", "c2", "c3"}));
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.values[0], (std::vector<double>{1.0, 4.0}));
  EXPECT_EQ(t.values[1], (std::vector<double>{2.5, 0.5}));
  EXPECT_EQ(t.values[2], (std::vector<double>{-3.0, 6.0}));
}

TEST(Table, CsvWithHeader) {
  const Table t = ParseTable("x, y ,z\n1,2,3\n 4 , 5,6\n", "t.csv");
  EXPECT_TRUE(t.has_header);
  ASSERT_EQ(t.columns, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(t.IndexOf("y"), 1);
  EXPECT_EQ(t.IndexOf("w"), -1);
  EXPECT_EQ(t.values[2], (std::vector<double>{3.0, 6.0}));
}

TEST(Table, WhitespaceWithHeaderAndCsvWithoutHeader) {
  const Table a = ParseTable("in1 in2 out\n1 2 3\n", "a.txt");
  EXPECT_TRUE(a.has_header);
  EXPECT_EQ(a.columns[2], "out");
  const Table b = ParseTable("1,2\n3,4\n", "b.csv");
  EXPECT_FALSE(b.has_header);
  EXPECT_EQ(b.columns, (std::vector<std::string>{"c1", "c2"}));
  EXPECT_EQ(b.values[1], (std::vector<double>{2.0, 4.0}));
}

TEST(Table, CommentsBlankLinesCrlfAndByteOrderMark) {
  const Table t = ParseTable(
      "\xEF\xBB\xBF# made by hand\r\n\r\na b\r\n  # inside\r\n1 2\r\n\r\n3 4\r\n", "t.txt");
  EXPECT_TRUE(t.has_header);
  EXPECT_EQ(t.values[0], (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(t.values[1], (std::vector<double>{2.0, 4.0}));
}

TEST(Table, BadCellIsReportedWithLineAndColumn) {
  std::string what;
  // Line 3 (the comment counts), the bad cell starts at character 3.
  EXPECT_EQ(FailureWhere("# c\n1 2 3\n4 x5 6\n", &what), "t.txt:3:3");
  EXPECT_NE(what.find("\"x5\""), std::string::npos) << what;
  EXPECT_NE(what.find("column 2 \"c2\""), std::string::npos) << what;
  EXPECT_EQ(FailureWhere("a,b\n1,2\n3,4cm\n", &what), "t.txt:3:3");
  EXPECT_NE(what.find("column 2 \"b\""), std::string::npos) << what;
}

TEST(Table, NonFiniteAndEmptyCellsAreRejected) {
  std::string what;
  EXPECT_EQ(FailureWhere("1 nan\n", &what), "t.txt:1:3");
  EXPECT_NE(what.find("not finite"), std::string::npos) << what;
  EXPECT_EQ(FailureWhere("1 2\n3 inf\n", &what), "t.txt:2:3");
  EXPECT_EQ(FailureWhere("1 1e999\n", &what), "t.txt:1:3");
  EXPECT_NE(what.find("range"), std::string::npos) << what;
  EXPECT_EQ(FailureWhere("a,b\n1,\n", &what), "t.txt:2:3");
  EXPECT_NE(what.find("empty cell"), std::string::npos) << what;
}

TEST(Table, RaggedRowsAreRejected) {
  std::string what;
  // Missing cell: just past the end of the line.
  EXPECT_EQ(FailureWhere("1 2 3\n4 5\n", &what), "t.txt:2:4");
  EXPECT_NE(what.find("expected 3 cells, found 2"), std::string::npos) << what;
  // Extra cell: at the extra cell.
  EXPECT_EQ(FailureWhere("a,b\n1,2\n3,4,5\n", &what), "t.txt:3:5");
  EXPECT_NE(what.find("extra cell"), std::string::npos) << what;
}

TEST(Table, HeaderProblemsAreRejected) {
  std::string what;
  EXPECT_EQ(FailureWhere("x 2 3\n1 2 3\n", &what), "t.txt:1:1");
  EXPECT_NE(what.find("mixes names and numbers"), std::string::npos) << what;
  EXPECT_EQ(FailureWhere("1 2 y\n", &what), "t.txt:1:5");
  EXPECT_EQ(FailureWhere("a b a\n1 2 3\n", &what), "t.txt:1:5");
  EXPECT_NE(what.find("duplicate column \"a\""), std::string::npos) << what;
  EXPECT_EQ(FailureWhere("a,,b\n", &what), "t.txt:1:3");
  EXPECT_EQ(FailureWhere("# only\n\n", &what), "t.txt:1:1");
  EXPECT_NE(what.find("empty table"), std::string::npos) << what;
  // A header and no data: too few rows (default at least 1).
  EXPECT_EQ(FailureWhere("a b\n", &what), "t.txt:2:1");
}

TEST(Table, CsvRoundTripIsBitIdentical) {
  Table t;
  t.columns = {"x", "y_cm"};
  t.values = {{0.1, -1e-300, 5e-324}, {1.0 / 3.0, 123456789.125, -0.0}};
  const std::string text = FormatTableCsv(t);
  const Table back = ParseTable(text, "round.csv");
  EXPECT_TRUE(back.has_header);
  ASSERT_EQ(back.columns, t.columns);
  for (size_t c = 0; c < 2; ++c) {
    for (size_t r = 0; r < 3; ++r) {
      EXPECT_EQ(std::signbit(back.values[c][r]), std::signbit(t.values[c][r]));
      EXPECT_EQ(back.values[c][r], t.values[c][r]);
    }
  }
  t.columns = {"x", "2"};  // would read back as a data line
  EXPECT_THROW(FormatTableCsv(t), Error);
  t.columns = {"x", "y"};
  t.values[1][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FormatTableCsv(t), Error);
}

TEST(Table, ReadsJangsMackeyGlassFiles) {
  const std::string dir = "data/benchmarks/mackey-glass/";
  for (const char* name : {"jang-example4-data.trn", "jang-example4-data.chk"}) {
    const std::string path = dir + name;
    ASSERT_TRUE(std::ifstream(path).good()) << "benchmark data not found: " << path;
    const Table t = ReadTable(path);
    EXPECT_FALSE(t.has_header);
    ASSERT_EQ(t.columns.size(), 5u) << path;
    ASSERT_EQ(t.rows(), 500u) << path;
    // Columns x(t-18) x(t-12) x(t-6) x(t) x(t+6) of consecutive t: the same series shifted by 6
    // samples per column, so row r + 6 of column c equals row r of column c + 1.
    for (size_t r = 0; r + 6 < t.rows(); ++r) {
      for (size_t c = 0; c + 1 < 5; ++c) {
        ASSERT_EQ(t.values[c][r + 6], t.values[c + 1][r]) << path << " row " << r << " col " << c;
      }
    }
    for (const std::vector<double>& col : t.values) {
      for (double v : col) ASSERT_TRUE(v > 0.2 && v < 1.5) << path;  // the series' range
    }
  }
  const Table trn = ReadTable(dir + "jang-example4-data.trn");
  EXPECT_EQ(trn.values[0][0], 9.4786900e-01);
  EXPECT_EQ(trn.values[4][0], 1.0516550e+00);
}

TEST(Table, StaticDataTakesNamedColumnsRowMajor) {
  const Table t = ParseTable("a,b,y\n1,2,3\n4,5,6\n", "t.csv");
  const RegressionData d = MakeStaticData(t, {"b", "a"}, "y", "t.csv");
  EXPECT_EQ(d.num_rows, 2u);
  EXPECT_EQ(d.num_inputs, 2u);
  EXPECT_EQ(d.x, (std::vector<double>{2, 1, 5, 4}));
  EXPECT_EQ(d.y, (std::vector<double>{3, 6}));
  EXPECT_EQ(d.X(1, 1), 4.0);
  EXPECT_EQ(d.input_names, (std::vector<std::string>{"b", "a"}));
  try {
    MakeStaticData(t, {"a", "q"}, "y", "t.csv");
    FAIL() << "missing column accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "t.csv");
    EXPECT_NE(e.what_only().find("\"q\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeStaticData(t, {"a", "a"}, "y", "t.csv"), Error);
  EXPECT_THROW(MakeStaticData(t, {"a", "y"}, "y", "t.csv"), Error);
  EXPECT_THROW(MakeStaticData(t, {}, "y", "t.csv"), Error);
}

}  // namespace
}  // namespace anfis
