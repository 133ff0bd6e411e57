#include "anfis/report/html.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/report/plot.h"
#include "support/expect_error.h"
#include "support/scratch_dir.h"

namespace anfis {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A small well-formedness check of the page's markup: every element that is not void (HTML) or
// self-closed (SVG's "/>") is closed, in order; comments and <!DOCTYPE> are skipped; a '<' in
// text would read as a tag and, as nothing closes it, fail. Returns "" or the first problem.
std::string CheckBalanced(const std::string& html) {
  static const std::set<std::string> kVoid = {"meta", "img", "br", "hr", "link", "input"};
  std::vector<std::string> open;
  size_t i = 0;
  while ((i = html.find('<', i)) != std::string::npos) {
    if (html.compare(i, 4, "<!--") == 0) {
      const size_t end = html.find("-->", i);
      if (end == std::string::npos) return "unterminated comment";
      i = end + 3;
      continue;
    }
    if (html.compare(i, 2, "<!") == 0) {
      i = html.find('>', i);
      if (i == std::string::npos) return "unterminated declaration";
      continue;
    }
    if (html.compare(i, 2, "<?") == 0) return "a processing instruction at " + std::to_string(i);
    // The tag's end, past quoted attribute values.
    size_t end = i + 1;
    char quote = 0;
    for (; end < html.size(); ++end) {
      if (quote != 0) {
        if (html[end] == quote) quote = 0;
      } else if (html[end] == '"' || html[end] == '\'') {
        quote = html[end];
      } else if (html[end] == '>') {
        break;
      }
    }
    if (end >= html.size()) return "unterminated tag at " + std::to_string(i);
    const bool closing = html[i + 1] == '/';
    const size_t name_begin = i + (closing ? 2 : 1);
    size_t name_end = name_begin;
    while (name_end < end && html[name_end] != ' ' && html[name_end] != '\n' &&
           html[name_end] != '\t' && html[name_end] != '/' && html[name_end] != '>') {
      ++name_end;
    }
    const std::string name = html.substr(name_begin, name_end - name_begin);
    if (name.empty()) return "a tag without a name at " + std::to_string(i);
    if (closing) {
      if (open.empty() || open.back() != name) {
        return "</" + name + "> closes " + (open.empty() ? std::string("nothing") : open.back());
      }
      open.pop_back();
    } else if (html[end - 1] != '/' && kVoid.count(name) == 0) {
      open.push_back(name);
    }
    i = end + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> is not closed";
  return "";
}

// Every value of id="..." or id='...' in the text.
std::vector<std::string> Ids(const std::string& html) {
  std::vector<std::string> ids;
  for (size_t at = html.find("id="); at != std::string::npos; at = html.find("id=", at + 1)) {
    const char quote = html[at + 3];
    if (quote != '"' && quote != '\'') continue;
    if (at == 0 || (html[at - 1] != ' ' && html[at - 1] != '\n' && html[at - 1] != '\t')) continue;
    const size_t end = html.find(quote, at + 4);
    ids.push_back(html.substr(at + 4, end - at - 4));
  }
  return ids;
}

std::string Base64Decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text) {
    if (c == '=') break;
    bits = bits << 6 | static_cast<unsigned>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>(bits >> count & 0xff);
    }
  }
  return out;
}

TEST(CheckBalancedTest, CatchesWhatItIsFor) {
  EXPECT_EQ(CheckBalanced("<p>a<br><img src='>'></p><svg><g/></svg>"), "");
  EXPECT_NE(CheckBalanced("<p><b>a</p></b>"), "");
  EXPECT_NE(CheckBalanced("<p>a < b</p>"), "");
  EXPECT_NE(CheckBalanced("<div>"), "");
  EXPECT_NE(CheckBalanced("<?xml version='1.0'?><svg></svg>"), "");
}

TEST(HtmlEscapeTest, MarkupCharactersAndControls) {
  EXPECT_EQ(HtmlEscape("a < b && c > \"d\" 'e'"),
            "a &lt; b &amp;&amp; c &gt; &quot;d&quot; &#39;e&#39;");
  EXPECT_EQ(HtmlEscape("tab\there\nline\r"), "tab\there\nline\r");
  EXPECT_EQ(HtmlEscape(std::string("nul\0bel\x07"
                                   "del\x7f",
                                   12)),
            "nul\\x00bel\\x07del\\x7F");
  EXPECT_EQ(HtmlEscape("h\xc3\xb6he 3 \xc2\xb5m"), "h\xc3\xb6he 3 \xc2\xb5m");  // UTF-8 unchanged
  EXPECT_EQ(HtmlEscape("&amp;"), "&amp;amp;");
}

TEST(Base64Test, Rfc4648Vectors) {
  EXPECT_EQ(Base64Encode("Man"), "TWFu");
  EXPECT_EQ(Base64Encode("Ma"), "TWE=");
  EXPECT_EQ(Base64Encode("M"), "TQ==");
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode(std::string("\x00\xff\xfe", 3)), "AP/+");
}

TEST(Base64Test, EveryByteRoundTrips) {
  std::string bytes;
  for (int b = 0; b < 256; ++b) bytes += static_cast<char>(b);
  for (size_t n = 254; n <= 256; ++n) {
    const std::string encoded = Base64Encode(bytes.substr(0, n));
    EXPECT_EQ(encoded.size(), (n + 2) / 3 * 4);
    EXPECT_EQ(Base64Decode(encoded), bytes.substr(0, n));
  }
}

// The minimal PNG signature followed by a few bytes: what InlinePng checks.
const std::string kPngBytes = std::string("\x89PNG\r\n\x1a\n", 8) + "IHDR";

HtmlPage FullPage() {
  HtmlPage page("Campaign <2026> & more");
  page.Heading(1, "Campaign <2026> & more");
  page.Paragraph("Detection rate of \"h1 offset\": 81/263 runs.");
  page.Table({"fault", "runs", "detected"}, {{"h1 <offset>", "263", "81"}, {"q23 clog", "10", "0"}},
             "lrr");
  page.Preformatted("\nfault  runs\nh1     263\n");
  page.InlinePng(kPngBytes, "delay <CDF>");
  return page;
}

TEST(HtmlPageTest, ADocumentWithBalancedTagsAndEscapedText) {
  const std::string html = FullPage().Render();
  EXPECT_EQ(html.rfind("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">", 0),
            0u);
  EXPECT_EQ(CheckBalanced(html), "");
  EXPECT_NE(html.find("<title>Campaign &lt;2026&gt; &amp; more</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>Campaign &lt;2026&gt; &amp; more</h1>\n"), std::string::npos);
  EXPECT_NE(html.find("<p>Detection rate of &quot;h1 offset&quot;: 81/263 runs.</p>\n"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><th>fault</th><th class=\"r\">runs</th><th class=\"r\">detected</th>"
                      "</tr>\n"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>h1 &lt;offset&gt;</td><td class=\"r\">263</td>"
                      "<td class=\"r\">81</td></tr>\n"),
            std::string::npos);
  // The newline after <pre> is the one a parser drops; the text's own first newline stays.
  EXPECT_NE(html.find("<pre>\n\nfault  runs\nh1     263\n</pre>\n"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"data:image/png;base64," + Base64Encode(kPngBytes) +
                      "\" alt=\"delay &lt;CDF&gt;\">"),
            std::string::npos);
  // Self-contained: an inline style, no scripts, nothing fetched from elsewhere.
  EXPECT_EQ(Count(html, "<style>"), 1u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_EQ(html.back(), '\n');
}

TEST(HtmlPageTest, TheSameCallsGiveTheSameText) {
  EXPECT_EQ(FullPage().Render(), FullPage().Render());
  const HtmlPage empty("empty");
  EXPECT_EQ(CheckBalanced(empty.Render()), "");
  EXPECT_NE(empty.Render().find("<body>\n</body>\n</html>\n"), std::string::npos);
}

TEST(HtmlPageTest, MarkupInTextIsShownNotRun) {
  HtmlPage page("x");
  page.Paragraph("<script>alert('x')</script>");
  page.Table({"<b>"}, {{"</td></tr></table>"}});
  page.Preformatted("</pre><img src=x>");
  const std::string html = page.Render();
  EXPECT_EQ(CheckBalanced(html), "");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;"), std::string::npos);
}

TEST(HtmlPageTest, RejectsWhatCannotBeValidHtml) {
  HtmlPage page("x");
  test::ExpectError([&] { page.Heading(0, "a"); }, "HtmlPage::Heading", "1 ... 6");
  test::ExpectError([&] { page.Heading(7, "a"); }, "HtmlPage::Heading", "1 ... 6");
  test::ExpectError([&] { page.Table({}, {}); }, "HtmlPage::Table", "no column");
  test::ExpectError(
      [&] {
        page.Table({"a", "b"}, {{"1", "2"}, {"3"}});
      },
      "HtmlPage::Table", "row 2 has 1 cells");
  test::ExpectError([&] { page.Table({"a", "b"}, {}, "r"); }, "HtmlPage::Table", "2 columns");
  test::ExpectError([&] { page.Table({"a", "b"}, {}, "lc"); }, "HtmlPage::Table", "'r'");
  test::ExpectError([&] { page.InlinePng("GIF89a", "a"); }, "HtmlPage::InlinePng", "PNG");
  test::ExpectError([&] { page.InlinePng("", "a"); }, "HtmlPage::InlinePng", "PNG");
  test::ExpectError([&] { page.InlineSvg("<html></html>"); }, "HtmlPage::InlineSvg", "<svg>");
  test::ExpectError([&] { page.InlineSvg("<svgx></svgx>"); }, "HtmlPage::InlineSvg", "<svg>");
  test::ExpectError([&] { page.InlineSvg("<svg width='1'>"); }, "HtmlPage::InlineSvg", "</svg>");
  // Nothing of the failed calls reached the page.
  EXPECT_NE(page.Render().find("<body>\n</body>"), std::string::npos);
}

TEST(HtmlPageTest, InlineSvgDropsTheXmlPrologAndPrefixesIds) {
  const std::string svg =
      "\xEF\xBB\xBF<?xml version=\"1.0\" encoding=\"utf-8\"  standalone=\"no\"?>\n"
      "<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" [ <!ENTITY e \"<svg>\"> ]>\n"
      "<!-- made by hand -->\n"
      "<svg width=\"10\" height=\"10\" xmlns=\"http://www.w3.org/2000/svg\"\n"
      " xmlns:xlink=\"http://www.w3.org/1999/xlink\">\n"
      "<defs><circle id='gpDot' r='1'/><linearGradient id=\"grad\"/></defs>\n"
      "<g id=\"gnuplot_canvas\"><use xlink:href='#gpDot' x='5' y='5'/>"
      "<rect width=\"2\" height=\"2\" fill=\"url(#grad)\"/><text>grid=1 valid='x'</text></g>\n"
      "</svg>\n<!-- trailing -->\n";
  HtmlPage page("pictures");
  page.InlineSvg(svg);
  page.InlineSvg(svg);
  const std::string html = page.Render();
  EXPECT_EQ(CheckBalanced(html), "");
  EXPECT_EQ(Count(html, "<!DOCTYPE"), 1u);  // the page's own
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_EQ(html.find("\xEF\xBB\xBF"), std::string::npos);
  EXPECT_EQ(html.find("made by hand"), std::string::npos);
  EXPECT_EQ(html.find("trailing"), std::string::npos);
  EXPECT_NE(html.find("<div class=\"figure\">\n<svg width=\"10\""), std::string::npos);
  EXPECT_NE(html.find("</svg>\n</div>\n"), std::string::npos);
  // Ids and the references to them carry the picture's number, so they stay unique.
  EXPECT_NE(html.find("<circle id='svg1-gpDot'"), std::string::npos);
  EXPECT_NE(html.find("xlink:href='#svg1-gpDot'"), std::string::npos);
  EXPECT_NE(html.find("fill=\"url(#svg1-grad)\""), std::string::npos);
  EXPECT_NE(html.find("<g id=\"svg2-gnuplot_canvas\">"), std::string::npos);
  EXPECT_NE(html.find("xlink:href='#svg2-gpDot'"), std::string::npos);
  EXPECT_NE(html.find("grid=1 valid='x'"), std::string::npos);  // not an id
  const std::vector<std::string> ids = Ids(html);
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());
}

class HtmlPictureTest : public test::ScratchDirTest {
 protected:
  HtmlPictureTest() : test::ScratchDirTest("anfis_html_test_") {}
};

TEST_F(HtmlPictureTest, GnuplotPicturesEmbedAsValidMarkup) {
  // gnuplot is a dependency (scripts/install-deps.sh): its absence is a failure, not a skip.
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot is not installed (Debian: gnuplot-nox)";
  PlotScript script;
  script.body = "set title 'two'\nplot '-' using 1:2 with linespoints title 'a'\n0 1\n1 2\ne\n";
  script.width_px = 400;
  script.height_px = 300;
  const std::string svg_path = (dir_ / "a.svg").string();
  const std::string png_path = (dir_ / "a.png").string();
  RenderPlot(script, svg_path);
  RenderPlot(script, png_path);
  HtmlPage page("gnuplot");
  page.InlineSvg(ReadFile(svg_path));
  page.InlineSvg(ReadFile(svg_path));
  page.InlinePng(ReadFile(png_path), "the same picture as PNG");
  const std::string html = page.Render();
  EXPECT_EQ(CheckBalanced(html), "");
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(Count(html, "<svg"), 2u);
  const std::vector<std::string> ids = Ids(html);
  EXPECT_FALSE(ids.empty());
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());
  const size_t data = html.find("base64,");
  ASSERT_NE(data, std::string::npos);
  const size_t end = html.find('"', data);
  EXPECT_EQ(Base64Decode(html.substr(data + 7, end - data - 7)), ReadFile(png_path));
}

}  // namespace
}  // namespace anfis
