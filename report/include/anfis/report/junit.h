// JUnit XML, the test report CI systems read (GitLab, Jenkins, GitHub Actions reporters): one
// <testsuite> with one <testcase> per checked item and a <failure> for each item that failed.
//
// The document is pure text built from the cases, byte-identical for identical cases, with no
// timestamp or host name. Names and messages are escaped for XML 1.0 attribute values
// (XmlAttributeEscape), so any text a scenario or a criterion carries is safe to pass.
#pragma once

#include <string>
#include <vector>

namespace anfis {

// One checked item: its name and the criteria it missed (empty: passed). The failure message
// joins the problems with "; ".
struct JUnitCase {
  std::string name;
  std::vector<std::string> problems;
};

// <?xml ...?><testsuite name tests failures> then one <testcase classname=suite name=case> per
// case, in order; every line ends with '\n'.
std::string JUnitXml(const std::string& suite_name, const std::vector<JUnitCase>& cases);

// Text for an XML 1.0 attribute value: the five markup characters as entities; tab, newline and
// carriage return as character references (a raw one would be normalised to a space); the other
// C0 control characters, which XML 1.0 forbids even as references, as the visible text \xNN.
std::string XmlAttributeEscape(const std::string& text);

}  // namespace anfis
