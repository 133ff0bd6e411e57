#include "anfis/report/junit.h"

#include <cstdio>

#include "markup_entity.h"

namespace anfis {

std::string XmlAttributeEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20) {
      char buf[8];
      if (c == '\t' || c == '\n' || c == '\r') {
        std::snprintf(buf, sizeof buf, "&#%d;", u);
      } else {
        std::snprintf(buf, sizeof buf, "\\x%02X", u);
      }
      out += buf;
      continue;
    }
    const char* entity = report_internal::MarkupEntity(c, false);
    if (entity != nullptr) {
      out += entity;
    } else {
      out += c;
    }
  }
  return out;
}

std::string JUnitXml(const std::string& suite_name, const std::vector<JUnitCase>& cases) {
  int failed = 0;
  for (const JUnitCase& c : cases) failed += c.problems.empty() ? 0 : 1;
  const std::string suite = XmlAttributeEscape(suite_name);
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"" + suite +
                  "\" tests=\"" + std::to_string(cases.size()) + "\" failures=\"" +
                  std::to_string(failed) + "\">\n";
  for (const JUnitCase& c : cases) {
    x += "  <testcase classname=\"" + suite + "\" name=\"" + XmlAttributeEscape(c.name) + "\"";
    if (c.problems.empty()) {
      x += "/>\n";
      continue;
    }
    std::string all;
    for (const auto& p : c.problems) all += (all.empty() ? "" : "; ") + p;
    x += ">\n    <failure message=\"" + XmlAttributeEscape(all) + "\"/>\n  </testcase>\n";
  }
  x += "</testsuite>\n";
  return x;
}

}  // namespace anfis
