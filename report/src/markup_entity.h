// The character references of the markup characters, shared by the XML of junit.cc and the HTML
// of html.cc.
#pragma once

namespace anfis::report_internal {

// "&amp;", "&lt;", "&gt;", "&quot;" for & < > " (and "&#39;" for ' when `apostrophe`); nullptr
// for any other character.
inline const char* MarkupEntity(char c, bool apostrophe) {
  switch (c) {
    case '&':
      return "&amp;";
    case '<':
      return "&lt;";
    case '>':
      return "&gt;";
    case '"':
      return "&quot;";
    case '\'':
      return apostrophe ? "&#39;" : nullptr;
    default:
      return nullptr;
  }
}

}  // namespace anfis::report_internal
