// One self-contained HTML5 page for reports a person opens in a browser or attaches to a ticket:
// headings, paragraphs, tables, preformatted text and pictures, with everything inline (a <style>
// in the head, SVG as markup, PNG as a base64 data URI), so the single file can be mailed or
// archived on its own. No scripts, no fonts, no links to anything outside the file.
//
// The page is pure text built from the calls in order; the same calls give the same text byte for
// byte (no timestamp, no host name, no random ids). Text passed in is UTF-8 and is escaped
// (HtmlEscape), so names and messages from any source are shown as written, never read as markup.
// Pictures are trusted markup: InlineSvg embeds the SVG document it is given (e.g. RenderPlot's
// output), InlinePng checks only the PNG signature.
//
// Errors: anfis::Error (where = "HtmlPage::<method>") for a call whose arguments cannot make valid
// HTML (a heading level outside 1 ... 6, a table row of the wrong width, text that is not an SVG
// document or PNG bytes that are not a PNG).
#pragma once

#include <string>
#include <vector>

namespace anfis {

// Text for HTML content and (quoted) attribute values: & < > " ' as the entities &amp; &lt; &gt;
// &quot; &#39;; the control characters that HTML forbids (C0 except tab, newline and carriage
// return, and DEL) as the visible text \xNN. Other bytes, UTF-8 included, pass unchanged.
std::string HtmlEscape(const std::string& text);

// RFC 4648 base64 of arbitrary bytes, with '=' padding and no line breaks: "Man" -> "TWFu",
// "Ma" -> "TWE=", "" -> "".
std::string Base64Encode(const std::string& bytes);

class HtmlPage {
 public:
  // `title` names the page (the <title>, shown in the browser's tab); the body shows nothing until
  // something is added (call Heading(1, title) for a visible title).
  explicit HtmlPage(std::string title);

  // <h1> ... <h6>; throws Error for a level outside 1 ... 6.
  void Heading(int level, const std::string& text);
  // One paragraph of text.
  void Paragraph(const std::string& text);
  // A table with one header row. `alignment` has one letter per column, 'l' (left) or 'r' (right,
  // for numbers, which then line up when printed with the same decimals), e.g. "lrrr"; empty: all
  // left. Throws Error when the header is empty, a row has not header.size() cells, or
  // `alignment` is neither empty nor one 'l' or 'r' per column.
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows, const std::string& alignment = "");
  // Text in a fixed-width font with its line breaks and blanks kept (a text table, a log excerpt).
  void Preformatted(const std::string& text);
  // An SVG document, e.g. a picture from RenderPlot, as inline markup. What precedes the root
  // <svg> element (a byte order mark, the XML declaration, a DOCTYPE, comments) and what follows
  // its end tag are dropped; every id in it (id="...", with the references href="#..." and
  // url(#...)) gets the prefix "svg<k>-" for the k-th picture of the page, so that pictures of
  // the same program (gnuplot names its elements alike) do not share ids. Throws Error when the
  // text has no <svg ...> ... </svg> element after the prolog.
  void InlineSvg(const std::string& svg_text);
  // PNG bytes (e.g. a file RenderPlot wrote, read in binary) as <img
  // src="data:image/png;base64,..."> with the alternative text `alt`. Throws Error when the bytes
  // do not start with the PNG signature.
  void InlinePng(const std::string& png_bytes, const std::string& alt);

  // The whole document: <!DOCTYPE html>, head (charset, viewport, title, style) and body with the
  // parts in the order added; every line ends with '\n'.
  std::string Render() const;

 private:
  std::string title_;
  std::string body_;
  int svg_count_ = 0;
};

}  // namespace anfis
