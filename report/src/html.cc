#include "anfis/report/html.h"

#include <cctype>
#include <cstddef>
#include <cstdio>
#include <utility>

#include "anfis/core/util/error.h"
#include "markup_entity.h"

namespace anfis {
namespace {

// Light and readable in print: system fonts, numbers in tabular figures, thin table rules.
constexpr const char* kStyle =
    "body { font-family: system-ui, -apple-system, 'Segoe UI', Roboto, 'DejaVu Sans', sans-serif;"
    " margin: 2em auto; max-width: 72em; padding: 0 1em; color: #1a1a1a; background: #ffffff;"
    " line-height: 1.4; }\n"
    "h1, h2, h3, h4, h5, h6 { line-height: 1.2; margin: 1.2em 0 0.5em; }\n"
    "table { border-collapse: collapse; margin: 0.8em 0; font-variant-numeric: tabular-nums; }\n"
    "th, td { border-bottom: 1px solid #d0d0d0; padding: 0.25em 0.8em; text-align: left;"
    " vertical-align: top; }\n"
    "th { border-bottom: 2px solid #808080; }\n"
    "th.r, td.r { text-align: right; }\n"
    "tbody tr:nth-child(even) { background: #f6f6f6; }\n"
    "pre { background: #f6f6f6; border: 1px solid #e0e0e0; padding: 0.6em; overflow-x: auto; }\n"
    ".figure { margin: 1em 0; }\n"
    ".figure svg, .figure img { max-width: 100%; height: auto; }\n";

bool StartsWithAt(const std::string& text, std::size_t at, const char* prefix) {
  return text.compare(at, std::char_traits<char>::length(prefix), prefix) == 0;
}

bool StartsWithAtNoCase(const std::string& text, std::size_t at, const char* prefix) {
  const std::size_t n = std::char_traits<char>::length(prefix);
  if (at + n > text.size()) return false;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::tolower(static_cast<unsigned char>(text[at + k])) !=
        std::tolower(static_cast<unsigned char>(prefix[k]))) {
      return false;
    }
  }
  return true;
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Where the root <svg> element starts, past a byte order mark, XML declaration, processing
// instructions, comments and a DOCTYPE (with its internal subset); npos when something else comes
// first.
std::size_t SkipSvgProlog(const std::string& svg) {
  std::size_t i = StartsWithAt(svg, 0, "\xEF\xBB\xBF") ? 3 : 0;
  while (i < svg.size()) {
    if (IsSpace(svg[i])) {
      ++i;
    } else if (StartsWithAt(svg, i, "<?")) {
      const std::size_t end = svg.find("?>", i + 2);
      if (end == std::string::npos) return std::string::npos;
      i = end + 2;
    } else if (StartsWithAt(svg, i, "<!--")) {
      const std::size_t end = svg.find("-->", i + 4);
      if (end == std::string::npos) return std::string::npos;
      i = end + 3;
    } else if (StartsWithAtNoCase(svg, i, "<!DOCTYPE")) {
      int depth = 0;
      std::size_t k = i + 9;
      for (; k < svg.size(); ++k) {
        if (svg[k] == '[') ++depth;
        if (svg[k] == ']') --depth;
        if (svg[k] == '>' && depth <= 0) break;
      }
      if (k >= svg.size()) return std::string::npos;
      i = k + 1;
    } else {
      break;
    }
  }
  if (!StartsWithAt(svg, i, "<svg")) return std::string::npos;
  const std::size_t after = i + 4;
  if (after >= svg.size() || !(IsSpace(svg[after]) || svg[after] == '>' || svg[after] == '/')) {
    return std::string::npos;
  }
  return i;
}

// `svg` with `prefix` put in front of every id and of every local reference to one: id="x" and
// id='x' after a blank, href="#x" (also xlink:href) and url(#x).
std::string PrefixSvgIds(const std::string& svg, const std::string& prefix) {
  std::string out;
  out.reserve(svg.size() + svg.size() / 20);
  std::size_t i = 0;
  while (i < svg.size()) {
    const bool quote_follows_id = i + 3 < svg.size() && (svg[i + 3] == '"' || svg[i + 3] == '\'');
    if (i > 0 && IsSpace(svg[i - 1]) && StartsWithAt(svg, i, "id=") && quote_follows_id) {
      out.append(svg, i, 4);
      out += prefix;
      i += 4;
      continue;
    }
    if (StartsWithAt(svg, i, "href=") && i + 6 < svg.size() &&
        (svg[i + 5] == '"' || svg[i + 5] == '\'') && svg[i + 6] == '#') {
      out.append(svg, i, 7);
      out += prefix;
      i += 7;
      continue;
    }
    if (StartsWithAt(svg, i, "url(#")) {
      out.append(svg, i, 5);
      out += prefix;
      i += 5;
      continue;
    }
    out += svg[i];
    ++i;
  }
  return out;
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (const char* entity = report_internal::MarkupEntity(ch, true)) {
      out += entity;
    } else if ((u < 0x20 && ch != '\t' && ch != '\n' && ch != '\r') || u == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02X", u);
      out += buffer;
    } else {
      out += ch;
    }
  }
  return out;
}

std::string Base64Encode(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

HtmlPage::HtmlPage(std::string title) : title_(std::move(title)) {}

void HtmlPage::Heading(int level, const std::string& text) {
  if (level < 1 || level > 6) {
    throw Error("HtmlPage::Heading",
                "the heading level must be in 1 ... 6, not " + std::to_string(level));
  }
  const std::string tag = "h" + std::to_string(level);
  body_ += "<" + tag + ">" + HtmlEscape(text) + "</" + tag + ">\n";
}

void HtmlPage::Paragraph(const std::string& text) { body_ += "<p>" + HtmlEscape(text) + "</p>\n"; }

void HtmlPage::Table(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows,
                     const std::string& alignment) {
  if (header.empty()) throw Error("HtmlPage::Table", "the header names no column");
  if (!alignment.empty()) {
    if (alignment.size() != header.size()) {
      throw Error("HtmlPage::Table", "the alignment \"" + alignment + "\" has " +
                                         std::to_string(alignment.size()) + " letters for " +
                                         std::to_string(header.size()) + " columns");
    }
    if (alignment.find_first_not_of("lr") != std::string::npos) {
      throw Error("HtmlPage::Table",
                  "the alignment \"" + alignment + "\" may hold only 'l' (left) and 'r' (right)");
    }
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != header.size()) {
      throw Error("HtmlPage::Table", "row " + std::to_string(r + 1) + " has " +
                                         std::to_string(rows[r].size()) + " cells, the header " +
                                         std::to_string(header.size()));
    }
  }
  auto cell = [&alignment](const char* tag, std::size_t column, const std::string& text) {
    const bool right = !alignment.empty() && alignment[column] == 'r';
    return std::string("<") + tag + (right ? " class=\"r\">" : ">") + HtmlEscape(text) + "</" +
           tag + ">";
  };
  std::string s = "<table>\n<thead>\n<tr>";
  for (std::size_t c = 0; c < header.size(); ++c) s += cell("th", c, header[c]);
  s += "</tr>\n</thead>\n<tbody>\n";
  for (const auto& row : rows) {
    s += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) s += cell("td", c, row[c]);
    s += "</tr>\n";
  }
  s += "</tbody>\n</table>\n";
  body_ += s;
}

void HtmlPage::Preformatted(const std::string& text) {
  // A parser drops one newline right after <pre>; this one is it, so a text starting with a
  // newline keeps it.
  body_ += "<pre>\n" + HtmlEscape(text) + "</pre>\n";
}

void HtmlPage::InlineSvg(const std::string& svg_text) {
  const std::size_t begin = SkipSvgProlog(svg_text);
  if (begin == std::string::npos) {
    throw Error("HtmlPage::InlineSvg",
                "the text is not an SVG document: no <svg> element after the prolog");
  }
  const std::size_t close = svg_text.rfind("</svg");
  const std::size_t end = close == std::string::npos ? close : svg_text.find('>', close);
  if (close == std::string::npos || close < begin || end == std::string::npos) {
    throw Error("HtmlPage::InlineSvg", "the SVG document has no </svg> end tag");
  }
  ++svg_count_;
  const std::string prefix = "svg" + std::to_string(svg_count_) + "-";
  body_ += "<div class=\"figure\">\n" +
           PrefixSvgIds(svg_text.substr(begin, end + 1 - begin), prefix) + "\n</div>\n";
}

void HtmlPage::InlinePng(const std::string& png_bytes, const std::string& alt) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  if (png_bytes.compare(0, kSignature.size(), kSignature) != 0) {
    throw Error("HtmlPage::InlinePng", "the bytes are not a PNG picture (no PNG signature)");
  }
  body_ += "<div class=\"figure\"><img src=\"data:image/png;base64," + Base64Encode(png_bytes) +
           "\" alt=\"" + HtmlEscape(alt) + "\"></div>\n";
}

std::string HtmlPage::Render() const {
  std::string s;
  s += "<!DOCTYPE html>\n";
  s += "<html lang=\"en\">\n";
  s += "<head>\n";
  s += "<meta charset=\"utf-8\">\n";
  s += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  s += "<title>" + HtmlEscape(title_) + "</title>\n";
  s += "<style>\n";
  s += kStyle;
  s += "</style>\n";
  s += "</head>\n";
  s += "<body>\n";
  s += body_;
  s += "</body>\n";
  s += "</html>\n";
  return s;
}

}  // namespace anfis
