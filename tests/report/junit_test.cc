// JUnit XML (report/junit.h) and the compact Markdown layout of SummaryTable (report/progress.h):
// the exact text CI systems and readers get.
#include "anfis/report/junit.h"

#include <gtest/gtest.h>

#include <string>

#include "anfis/report/progress.h"

namespace anfis {
namespace {

TEST(JUnitXml, CountsCasesAndFailuresAndJoinsProblems) {
  const std::string xml =
      JUnitXml("suite", {{"passes", {}}, {"fails", {"too late", "overflow"}}, {"ok", {}}});
  EXPECT_EQ(xml,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<testsuite name=\"suite\" tests=\"3\" failures=\"1\">\n"
            "  <testcase classname=\"suite\" name=\"passes\"/>\n"
            "  <testcase classname=\"suite\" name=\"fails\">\n"
            "    <failure message=\"too late; overflow\"/>\n"
            "  </testcase>\n"
            "  <testcase classname=\"suite\" name=\"ok\"/>\n"
            "</testsuite>\n");
}

TEST(JUnitXml, AnEmptySuiteIsWellFormed) {
  EXPECT_EQ(JUnitXml("s", {}),
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<testsuite name=\"s\" tests=\"0\" failures=\"0\">\n</testsuite>\n");
}

TEST(XmlAttributeEscape, MarkupAndControlCharacters) {
  EXPECT_EQ(XmlAttributeEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c'");
  EXPECT_EQ(XmlAttributeEscape("t\tn\nr\r"), "t&#9;n&#10;r&#13;");
  EXPECT_EQ(XmlAttributeEscape(std::string("nul\0\x01\x1f", 6)), "nul\\x00\\x01\\x1F");
  EXPECT_EQ(XmlAttributeEscape("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 passes through
}

TEST(SummaryTableMarkdown, CompactLayoutDoesNotPad) {
  SummaryTable t({{"scenario", SummaryTable::Align::kLeft}, {"delay [s]"}});
  t.AddRow({"stuck", "3"});
  t.AddRow({"a much longer name", "12"});
  EXPECT_EQ(t.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact),
            "| scenario | delay [s] |\n"
            "| --- | --: |\n"
            "| stuck | 3 |\n"
            "| a much longer name | 12 |\n");
  // The default layout pads every cell to its column.
  EXPECT_EQ(t.FormatMarkdown(),
            "| scenario           | delay [s] |\n"
            "| ------------------ | --------: |\n"
            "| stuck              |         3 |\n"
            "| a much longer name |        12 |\n");
}

}  // namespace
}  // namespace anfis
