#include "anfis/core/imex/fis_format.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string_view>
#include <utility>

#include "../log/text_cells.h"
#include "anfis/core/imex/static_model.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/version.h"

namespace anfis::imex {

namespace {

using runtime::MembershipKind;
using runtime::Partition;

// ----------------------------------------------------------------------------------- writing

std::string Vector(const std::vector<double>& values) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? " " : "") + FormatMaxDigits(values[i]);
  return s + "]";
}

// A name as the file can hold it: a quote would end the string, and Octave's readfis reads a
// name only up to the first blank. Anything replaced is reported in *dropped.
std::string FisName(const std::string& name, const std::string& what,
                    std::vector<std::string>* dropped) {
  std::string out = name;
  for (char& c : out) {
    if (c == '\'' || c == ' ' || c == '\t') c = '_';
  }
  if (out != name) {
    dropped->push_back(what + " \"" + name + "\" written as \"" + out +
                       "\" (a .fis name holds no quotes, and Octave's readfis stops at a blank)");
  }
  return out;
}

// A Range the readers accept: finite, lo < hi.
std::pair<double, double> SaneRange(double lo, double hi) {
  constexpr double kMax = std::numeric_limits<double>::max();
  lo = std::clamp(lo, -kMax, kMax);
  hi = std::clamp(hi, -kMax, kMax);
  if (!(lo < hi)) {
    lo = std::nextafter(lo, -kMax);
    hi = std::nextafter(hi, kMax);
  }
  return {lo, hi};
}

// The hull of the rule consequents f_r (eq. (14)) over the box of input ranges: y (eq. (15)) is a
// convex combination of the f_r, so it stays inside for every input in the box.
std::pair<double, double> OutputRange(const AnfisModel& m,
                                      const std::vector<std::pair<double, double>>& inputs) {
  double lo = 0.0, hi = 0.0;
  for (size_t r = 0; r < m.num_rules(); ++r) {
    double f_lo = m.constant(r), f_hi = m.constant(r);
    for (size_t i = 0; i < m.num_inputs(); ++i) {
      const double a = m.coefficient(r, i) * inputs[i].first;
      const double b = m.coefficient(r, i) * inputs[i].second;
      f_lo += std::min(a, b);
      f_hi += std::max(a, b);
    }
    lo = r == 0 ? f_lo : std::min(lo, f_lo);
    hi = r == 0 ? f_hi : std::max(hi, f_hi);
  }
  return SaneRange(lo, hi);
}

std::string RangeLine(std::pair<double, double> range) {
  return "Range=" + Vector({range.first, range.second}) + "\n";
}

std::string MfLine(size_t input, size_t j, const MembershipFunction& mf) {
  const std::string head = "MF" + std::to_string(j + 1) + "='in" + std::to_string(input + 1) +
                           "mf" + std::to_string(j + 1) + "':";
  if (mf.kind == MembershipKind::kGaussian) {
    return head + "'gaussmf'," + Vector({mf.width, mf.centre}) + "\n";
  }
  return head + "'gbellmf'," + Vector({mf.width, mf.shape, mf.centre}) + "\n";
}

// ----------------------------------------------------------------------------------- reading

constexpr size_t kMaxCount = 1000000;  // NumMFs, NumRules: far beyond any real model

std::string At(const std::string& source, size_t line, const std::string& field) {
  return source + ":" + std::to_string(line) + (field.empty() ? "" : ": " + field);
}

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

bool AllDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

struct Entry {
  size_t line = 0;
  std::string key;
  std::string_view value;  // trimmed
};

struct Section {
  std::string name;  // canonical: "System", "Input3", "Output1", "Rules"
  size_t line = 0;   // of the [header]
  std::vector<Entry> entries;
  std::vector<std::pair<size_t, std::string_view>> rule_lines;  // [Rules] only
};

// "Input 3" and "Input3" are both written by some tool; anything unknown is refused.
std::string CanonicalSection(std::string_view name) {
  name = Trim(name);
  if (name == "System" || name == "Rules") return std::string(name);
  for (std::string_view prefix : {std::string_view("Input"), std::string_view("Output")}) {
    if (name.substr(0, prefix.size()) != prefix) continue;
    const std::string_view digits = Trim(name.substr(prefix.size()));
    if (AllDigits(digits) && digits.size() < 7 && digits[0] != '0') {
      return std::string(prefix) + std::string(digits);
    }
  }
  return "";
}

// Splits the text into sections of key=value entries (or rule lines).
std::map<std::string, Section> SplitSections(const std::string& text, const std::string& source,
                                             size_t* end_line) {
  std::map<std::string, Section> sections;
  Section* current = nullptr;
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte order mark
  size_t line_no = 0;
  while (!rest.empty()) {
    const size_t nl = rest.find('\n');
    const std::string_view line = Trim(rest.substr(0, nl));
    rest.remove_prefix(nl == std::string_view::npos ? rest.size() : nl + 1);
    ++line_no;
    if (line.empty() || line[0] == '#' || line[0] == '%') continue;
    if (line[0] == '[') {
      const std::string name =
          line.back() == ']' ? CanonicalSection(line.substr(1, line.size() - 2)) : std::string();
      if (name.empty()) {
        throw Error(At(source, line_no, std::string(line)),
                    "unknown section (expected [System], [InputN], [Output1] or [Rules])");
      }
      const auto [it, fresh] = sections.emplace(name, Section{name, line_no, {}, {}});
      if (!fresh) {
        throw Error(At(source, line_no, "[" + name + "]"),
                    "section given twice (also line " + std::to_string(it->second.line) + ")");
      }
      current = &it->second;
      continue;
    }
    if (current == nullptr) {
      throw Error(At(source, line_no, ""), "content before the first [section]");
    }
    if (current->name == "Rules") {
      current->rule_lines.emplace_back(line_no, line);
      continue;
    }
    const size_t eq = line.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      throw Error(At(source, line_no, ""), "expected Key=value in [" + current->name + "]");
    }
    const std::string key(Trim(line.substr(0, eq)));
    for (const Entry& e : current->entries) {
      if (e.key == key) {
        throw Error(At(source, line_no, key), "given twice in [" + current->name + "] (also line " +
                                                  std::to_string(e.line) + ")");
      }
    }
    current->entries.push_back({line_no, key, Trim(line.substr(eq + 1))});
  }
  *end_line = line_no + 1;
  return sections;
}

// The entries of one section, checked against the keys it may hold.
class Fields {
 public:
  Fields(const Section& section, const std::string& source, const std::set<std::string>& known,
         bool allow_mf_keys)
      : section_(section), source_(source) {
    for (const Entry& e : section.entries) {
      const bool mf_key = allow_mf_keys && e.key.size() > 2 && e.key.compare(0, 2, "MF") == 0 &&
                          AllDigits(e.key.substr(2)) && e.key[2] != '0' && e.key.size() < 9;
      if (!mf_key && known.count(e.key) == 0) {
        throw Error(Where(e), "unknown field in [" + section.name + "]");
      }
    }
  }

  const Entry* Find(const std::string& key) const {
    for (const Entry& e : section_.entries) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }
  const Entry& Require(const std::string& key) const {
    const Entry* e = Find(key);
    if (e == nullptr) {
      throw Error(At(source_, section_.line, key), "missing in [" + section_.name + "]");
    }
    return *e;
  }
  std::string Where(const Entry& e) const { return At(source_, e.line, e.key); }
  const std::string& source() const { return source_; }

  // 'text' -> text; no quote inside, no control characters.
  std::string Quoted(const Entry& e) const {
    const std::string_view v = e.value;
    if (v.size() < 2 || v.front() != '\'' || v.back() != '\'') {
      throw Error(Where(e), "expected a quoted string, found " + std::string(v));
    }
    const std::string_view inner = v.substr(1, v.size() - 2);
    for (char c : inner) {
      if (c == '\'') throw Error(Where(e), "a quote inside a quoted string is not supported");
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        throw Error(Where(e), "control character in a string");
      }
    }
    return std::string(inner);
  }
  std::string NonEmptyName(const Entry& e) const {
    std::string name = Quoted(e);
    if (name.empty()) throw Error(Where(e), "must not be empty");
    return name;
  }
  size_t Count(const Entry& e, size_t min, size_t max) const {
    if (!AllDigits(e.value) || e.value.size() > 7) {
      throw Error(Where(e), "expected a whole number, found " + std::string(e.value));
    }
    const size_t n = static_cast<size_t>(std::stoul(std::string(e.value)));
    if (n < min || n > max) {
      throw Error(Where(e), std::to_string(n) + " is outside [" + std::to_string(min) + ", " +
                                std::to_string(max) + "]");
    }
    return n;
  }
  // Quoted string that must be one of `accepted` (refusing the methods we compute differently).
  void Method(const std::string& key, const std::string& accepted, bool required) const {
    const Entry* e = required ? &Require(key) : Find(key);
    if (e == nullptr) return;
    const std::string value = Quoted(*e);
    if (value != accepted) {
      throw Error(Where(*e), "'" + value + "' is not supported (only '" + accepted + "')");
    }
  }

 private:
  const Section& section_;
  const std::string& source_;
};

double Number(std::string_view token, const std::string& where) {
  double v = 0.0;
  switch (internal::ParseNumber(token, &v)) {
    case internal::NumberStatus::kOk:
      return v;
    case internal::NumberStatus::kNotANumber:
      throw Error(where, "not a number: " + std::string(token));
    case internal::NumberStatus::kOutOfRange:
      throw Error(where, "number out of range: " + std::string(token));
    case internal::NumberStatus::kNotFinite:
      break;
  }
  throw Error(where, "number not finite: " + std::string(token));
}

// "[a b c]" (blanks or single commas between numbers) -> {a, b, c}.
std::vector<double> NumberVector(std::string_view text, const std::string& where) {
  text = Trim(text);
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') {
    throw Error(where, "expected [numbers], found " + std::string(text));
  }
  std::vector<double> values;
  std::string_view rest = text.substr(1, text.size() - 2);
  bool need_value = false;  // after a comma
  while (true) {
    rest = Trim(rest);
    if (rest.empty()) break;
    if (rest[0] == ',') {
      if (values.empty() || need_value)
        throw Error(where, "misplaced comma in " + std::string(text));
      need_value = true;
      rest.remove_prefix(1);
      continue;
    }
    size_t end = 0;
    while (end < rest.size() && !IsBlank(rest[end]) && rest[end] != ',') ++end;
    values.push_back(Number(rest.substr(0, end), where));
    need_value = false;
    rest.remove_prefix(end);
  }
  if (need_value) throw Error(where, "misplaced comma in " + std::string(text));
  return values;
}

// One MF line: 'name':'type',[params].
struct MfSpec {
  std::string name;
  std::string type;
  std::vector<double> params;
};

MfSpec ParseMf(const Fields& fields, const Entry& e) {
  const std::string where = fields.Where(e);
  const std::string_view v = e.value;
  MfSpec mf;
  size_t pos = 0;
  auto expect = [&](char c) {
    while (pos < v.size() && IsBlank(v[pos])) ++pos;
    if (pos >= v.size() || v[pos] != c) {
      throw Error(where, std::string("expected 'name':'type',[parameters] (missing '") + c + "')");
    }
    ++pos;
  };
  auto quoted = [&]() {
    expect('\'');
    const size_t close = v.find('\'', pos);
    if (close == std::string_view::npos) throw Error(where, "unterminated quoted string");
    std::string s(v.substr(pos, close - pos));
    pos = close + 1;
    return s;
  };
  mf.name = quoted();
  expect(':');
  mf.type = quoted();
  expect(',');
  mf.params = NumberVector(v.substr(pos), where);
  return mf;
}

void ExpectParamCount(const MfSpec& mf, size_t count, const std::string& order,
                      const std::string& where) {
  if (mf.params.size() != count) {
    throw Error(where, mf.type + " takes " + std::to_string(count) + " parameters " + order +
                           ", found " + std::to_string(mf.params.size()));
  }
}

void ExpectPositive(double v, const std::string& what, const std::string& where) {
  if (!(v > 0.0)) throw Error(where, what + " must be > 0, found " + FormatMaxDigits(v));
}

MembershipFunction InputMf(const MfSpec& mf, const std::string& where) {
  if (mf.type == "gaussmf") {
    ExpectParamCount(mf, 2, "[sigma c]", where);
    ExpectPositive(mf.params[0], "gaussmf sigma", where);
    return MembershipFunction::Gaussian(mf.params[1], mf.params[0]);
  }
  if (mf.type == "gbellmf") {
    ExpectParamCount(mf, 3, "[a b c]", where);
    ExpectPositive(mf.params[0], "gbellmf a", where);
    ExpectPositive(mf.params[1], "gbellmf b", where);
    return MembershipFunction::Bell(mf.params[0], mf.params[1], mf.params[2]);
  }
  throw Error(where,
              "input MF type '" + mf.type + "' is not supported (only 'gaussmf' and 'gbellmf')");
}

// A linear output MF as coefficients p_1..p_n followed by q.
std::vector<double> OutputMf(const MfSpec& mf, size_t n, const std::string& where) {
  if (mf.type == "linear") {
    ExpectParamCount(mf, n + 1, "[p_1 ... p_n q]", where);
    return mf.params;
  }
  if (mf.type == "constant") {
    ExpectParamCount(mf, 1, "[q]", where);
    std::vector<double> row(n + 1, 0.0);
    row[n] = mf.params[0];
    return row;
  }
  throw Error(where,
              "output MF type '" + mf.type + "' is not supported (only 'linear' and 'constant')");
}

void CheckRange(const Fields& fields) {
  const Entry* e = fields.Find("Range");
  if (e == nullptr) return;
  const std::vector<double> range = NumberVector(e->value, fields.Where(*e));
  if (range.size() != 2 || range[0] > range[1]) {
    throw Error(fields.Where(*e), "expected [lo hi] with lo <= hi");
  }
}

struct Variable {
  std::string name;
  std::string name_where;  // "file:line: Name"
  std::vector<MfSpec> mfs;
  std::vector<std::string> mf_where;  // "file:line: MFj" of each MF
};

Variable ReadVariable(const Section& section, const std::string& source) {
  const Fields fields(section, source, {"Name", "Range", "NumMFs"}, true);
  Variable var;
  const Entry& name = fields.Require("Name");
  var.name = fields.NonEmptyName(name);
  var.name_where = fields.Where(name);
  CheckRange(fields);
  const Entry& num_mfs = fields.Require("NumMFs");
  const size_t m = fields.Count(num_mfs, 1, kMaxCount);
  std::vector<const Entry*> lines(m, nullptr);
  for (const Entry& e : section.entries) {
    if (e.key.compare(0, 2, "MF") != 0) continue;
    const size_t j = static_cast<size_t>(std::stoul(e.key.substr(2)));
    if (j > m) {
      throw Error(fields.Where(e), "NumMFs=" + std::to_string(m) + " (line " +
                                       std::to_string(num_mfs.line) + ") has no MF" +
                                       std::to_string(j));
    }
    lines[j - 1] = &e;
  }
  for (size_t j = 0; j < m; ++j) {
    if (lines[j] == nullptr) {
      throw Error(fields.Where(num_mfs), "NumMFs=" + std::to_string(m) + " but no MF" +
                                             std::to_string(j + 1) + " in [" + section.name + "]");
    }
    var.mfs.push_back(ParseMf(fields, *lines[j]));
    var.mf_where.push_back(fields.Where(*lines[j]));
  }
  return var;
}

struct Rule {
  std::vector<size_t> mfs;  // 0-based, one per input
  size_t output = 0;        // 0-based output MF
};

// One MF index of a rule: a whole number in 1..count (refusing NOT, don't care, hedges).
size_t RuleIndex(std::string_view token, size_t count, const std::string& what,
                 const std::string& where) {
  const double v = Number(token, where);
  if (v == 0.0) {
    throw Error(where, what + " is 0 (\"don't care\"), which is not supported");
  }
  if (v < 0.0) throw Error(where, what + " is negative (NOT), which is not supported");
  if (v != std::floor(v)) {
    throw Error(where, what + " " + std::string(token) + " has a hedge, which is not supported");
  }
  if (v > static_cast<double>(count)) {
    throw Error(where, what + " " + std::string(token) + " is out of range: there are " +
                           std::to_string(count) + " MFs");
  }
  return static_cast<size_t>(v) - 1;
}

std::vector<std::string_view> Tokens(std::string_view text) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && IsBlank(text[i])) ++i;
    if (i == text.size()) break;
    const size_t b = i;
    while (i < text.size() && !IsBlank(text[i])) ++i;
    tokens.push_back(text.substr(b, i - b));
  }
  return tokens;
}

// "j_1 ... j_n, k (w) : c", also without the comma and with any blanks around the marks.
Rule ParseRule(std::string_view line, const std::string& where, const std::vector<Variable>& inputs,
               const Variable& output) {
  const size_t n = inputs.size();
  const std::string form = "expected \"j_1 ... j_n, k (weight) : connection\"";
  const size_t open = line.find('(');
  const size_t close = line.find(')');
  const size_t colon = line.find(':');
  if (open == std::string_view::npos || close == std::string_view::npos ||
      colon == std::string_view::npos || !(open < close && close < colon) ||
      !Trim(line.substr(close + 1, colon - close - 1)).empty()) {
    throw Error(where, form);
  }
  std::string_view indices = line.substr(0, open);
  std::vector<std::string_view> antecedent, consequent;
  const size_t comma = indices.find(',');
  if (comma != std::string_view::npos) {
    antecedent = Tokens(indices.substr(0, comma));
    consequent = Tokens(indices.substr(comma + 1));
    if (consequent.size() > 1 || antecedent.size() != n) {
      throw Error(where, form + " with " + std::to_string(n) + " input and 1 output indices");
    }
  } else {
    antecedent = Tokens(indices);
    if (antecedent.size() == n + 1) {
      consequent.push_back(antecedent.back());
      antecedent.pop_back();
    }
  }
  if (antecedent.size() != n || consequent.size() != 1) {
    throw Error(where, form + " with " + std::to_string(n) + " input and 1 output indices");
  }
  Rule rule;
  for (size_t i = 0; i < n; ++i) {
    rule.mfs.push_back(RuleIndex(antecedent[i], inputs[i].mfs.size(),
                                 "MF index of input " + std::to_string(i + 1), where));
  }
  rule.output = RuleIndex(consequent[0], output.mfs.size(), "output MF index", where);
  const std::vector<std::string_view> weight = Tokens(line.substr(open + 1, close - open - 1));
  if (weight.size() != 1) throw Error(where, "expected one weight in (...)");
  const double w = Number(weight[0], where);
  if (w != 1.0) {
    throw Error(where, "rule weight " + std::string(weight[0]) + " is not supported (only 1)");
  }
  const std::vector<std::string_view> connection = Tokens(line.substr(colon + 1));
  if (connection.size() != 1) throw Error(where, "expected the connection (1 = AND) after ':'");
  const double c = Number(connection[0], where);
  if (c == 2.0) throw Error(where, "OR rules (connection 2) are not supported (only 1 = AND)");
  if (c != 1.0) throw Error(where, "connection " + std::string(connection[0]) + " is not 1 (AND)");
  return rule;
}

// Builds the model from checked parts and says which structure it found.
FisImport BuildModel(const std::string& name, const std::vector<Variable>& inputs,
                     const std::vector<std::vector<MembershipFunction>>& input_mfs,
                     const Variable& output, const std::vector<std::vector<double>>& out_rows,
                     const std::vector<Rule>& rules, const std::string& source) {
  const size_t n = inputs.size();
  const size_t num_rules = rules.size();
  std::vector<size_t> counts;
  for (const Variable& v : inputs) counts.push_back(v.mfs.size());
  std::vector<ModelInput> model_inputs;
  for (const Variable& v : inputs) model_inputs.push_back({v.name, "", 0});

  bool grid = runtime::GridNumRules(counts.data(), n) == num_rules;
  bool scatter = true;
  for (size_t r = 0; r < num_rules; ++r) {
    for (size_t i = 0; i < n; ++i) {
      grid = grid && rules[r].mfs[i] == runtime::GridRuleMf(counts.data(), n, r, i);
      scatter = scatter && counts[i] == num_rules && rules[r].mfs[i] == r;
    }
  }
  FisImport out{
      grid ? AnfisModel::Grid(model_inputs, counts) : AnfisModel::Scatter(model_inputs, num_rules),
      {}};
  AnfisModel& m = out.model;
  m.set_name(name);
  m.set_output(output.name);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < m.mf_count(i); ++j) {
      const size_t k = grid ? j : rules[j].mfs[i];
      m.set_mf(i, j, input_mfs[i][k]);
    }
  }
  std::vector<bool> output_used(output.mfs.size(), false);
  for (size_t r = 0; r < num_rules; ++r) {
    const std::vector<double>& row = out_rows[rules[r].output];
    m.set_consequent(r, std::vector<double>(row.begin(), row.end() - 1), row[n]);
    output_used[rules[r].output] = true;
  }

  if (grid) {
    std::string shape;
    for (size_t i = 0; i < n; ++i) shape += (i ? " x " : "") + std::to_string(counts[i]);
    out.notes.push_back("grid partition: " + shape + " MFs, " + std::to_string(num_rules) +
                        " rules");
  } else if (scatter) {
    out.notes.push_back("scatter partition: " + std::to_string(num_rules) +
                        " rules, rule r uses MF r on every input");
  } else {
    out.notes.push_back(
        "the rules use the MFs neither in our grid order nor one MF per rule: built a scatter "
        "partition of " +
        std::to_string(num_rules) + " rules with a copy of the MFs each rule uses (same function)");
    for (size_t i = 0; i < n; ++i) {
      std::vector<bool> used(counts[i], false);
      for (const Rule& rule : rules) used[rule.mfs[i]] = true;
      const size_t unused = static_cast<size_t>(std::count(used.begin(), used.end(), false));
      if (unused > 0) {
        out.notes.push_back("input \"" + inputs[i].name + "\": " + std::to_string(unused) + " of " +
                            std::to_string(counts[i]) +
                            " MFs are used by no rule and were left out");
      }
    }
  }
  const size_t unused_out =
      static_cast<size_t>(std::count(output_used.begin(), output_used.end(), false));
  if (unused_out > 0) {
    out.notes.push_back(std::to_string(unused_out) + " of " + std::to_string(output.mfs.size()) +
                        " output MFs are used by no rule and were left out");
  }
  try {
    m.Validate();
  } catch (const Error& e) {
    throw Error(source, std::string("the file gives an invalid model: ") + e.what());
  }
  return out;
}

}  // namespace

FisExport WriteFis(const AnfisModel& model, const ExportOptions& options) {
  StaticModel sm = ToStaticModel(model);
  const AnfisModel& m = sm.model;
  FisExport out{"", std::move(sm.dropped)};
  const size_t n = m.num_inputs();
  const size_t num_rules = m.num_rules();

  const std::string name = FisName(m.name(), "model name", &out.dropped);
  std::vector<std::string> input_names;
  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < n; ++i) {
    input_names.push_back(FisName(m.inputs()[i].name, "input name", &out.dropped));
    const auto [it, fresh] = seen.emplace(input_names.back(), i);
    if (!fresh) {
      throw Error("/inputs/" + std::to_string(i) + "/name",
                  "\"" + m.inputs()[i].name + "\" and \"" + m.inputs()[it->second].name +
                      "\" are both written as \"" + input_names.back() + "\" in a .fis file");
    }
  }
  const std::string output_name = FisName(m.output(), "output name", &out.dropped);

  std::string& t = out.text;
  t += "% Fuzzy inference system written by anfis " + std::string(Version()) + " from model \"" +
       m.name() + "\".\n";
  if (!out.dropped.empty()) {
    t += "% Not in this file (kept only in the model JSON):\n";
    for (const std::string& d : out.dropped) t += "%   - " + d + "\n";
  }
  t += "\n[System]\n";
  t += "Name='" + name + "'\n";
  t += "Type='sugeno'\n";
  t += "Version=2.0\n";
  t += "NumInputs=" + std::to_string(n) + "\n";
  t += "NumOutputs=1\n";
  t += "NumRules=" + std::to_string(num_rules) + "\n";
  t += "AndMethod='prod'\n";
  t += "OrMethod='probor'\n";
  t += "ImpMethod='prod'\n";
  t += "AggMethod='sum'\n";
  t += "DefuzzMethod='wtaver'\n";

  std::vector<std::pair<double, double>> ranges = ExportRanges(m, options);
  for (auto& range : ranges) range = SaneRange(range.first, range.second);
  for (size_t i = 0; i < n; ++i) {
    t += "\n[Input" + std::to_string(i + 1) + "]\n";
    t += "Name='" + input_names[i] + "'\n";
    t += RangeLine(ranges[i]);
    t += "NumMFs=" + std::to_string(m.mf_count(i)) + "\n";
    for (size_t j = 0; j < m.mf_count(i); ++j) t += MfLine(i, j, m.mf(i, j));
  }

  t += "\n[Output1]\n";
  t += "Name='" + output_name + "'\n";
  t += RangeLine(OutputRange(m, ranges));
  t += "NumMFs=" + std::to_string(num_rules) + "\n";
  for (size_t r = 0; r < num_rules; ++r) {
    std::vector<double> row;
    for (size_t i = 0; i < n; ++i) row.push_back(m.coefficient(r, i));
    row.push_back(m.constant(r));
    t += "MF" + std::to_string(r + 1) + "='out1mf" + std::to_string(r + 1) + "':'linear'," +
         Vector(row) + "\n";
  }

  t += "\n[Rules]\n";
  for (size_t r = 0; r < num_rules; ++r) {
    for (size_t i = 0; i < n; ++i) t += (i ? " " : "") + std::to_string(m.RuleMf(r, i) + 1);
    t += ", " + std::to_string(r + 1) + " (1) : 1\n";
  }
  return out;
}

FisExport WriteFisFile(const AnfisModel& model, const std::string& path,
                       const ExportOptions& options) {
  FisExport out = WriteFis(model, options);
  WriteFileAtomically(path, out.text);
  return out;
}

FisImport ReadFis(const std::string& text, const std::string& source) {
  size_t end_line = 0;
  const std::map<std::string, Section> sections = SplitSections(text, source, &end_line);
  const auto section = [&](const std::string& name) -> const Section* {
    const auto it = sections.find(name);
    return it == sections.end() ? nullptr : &it->second;
  };

  const Section* system = section("System");
  if (system == nullptr) throw Error(At(source, end_line, "[System]"), "missing section");
  const Fields sys(*system, source,
                   {"Name", "Type", "Version", "NumInputs", "NumOutputs", "NumRules", "AndMethod",
                    "OrMethod", "ImpMethod", "AggMethod", "DefuzzMethod"},
                   false);
  const std::string name = sys.NonEmptyName(sys.Require("Name"));
  sys.Method("Type", "sugeno", true);
  if (const Entry* version = sys.Find("Version")) Number(version->value, sys.Where(*version));
  const Entry& num_inputs_entry = sys.Require("NumInputs");
  const size_t n = sys.Count(num_inputs_entry, 1, runtime::kMaxSugenoInputs);
  const Entry& num_outputs_entry = sys.Require("NumOutputs");
  if (sys.Count(num_outputs_entry, 1, kMaxCount) != 1) {
    throw Error(sys.Where(num_outputs_entry), "only one output is supported");
  }
  const Entry& num_rules_entry = sys.Require("NumRules");
  const size_t num_rules = sys.Count(num_rules_entry, 1, kMaxCount);
  sys.Method("AndMethod", "prod", true);
  // OrMethod matters only for OR rules, which are refused below; MATLAB's readfis forces
  // ImpMethod='prod' and AggMethod='sum' for a sugeno system when they are absent.
  if (const Entry* e = sys.Find("OrMethod")) sys.Quoted(*e);
  sys.Method("ImpMethod", "prod", false);
  sys.Method("AggMethod", "sum", false);
  sys.Method("DefuzzMethod", "wtaver", true);

  for (const auto& [key, s] : sections) {
    const bool input = key.compare(0, 5, "Input") == 0;
    const bool output = key.compare(0, 6, "Output") == 0;
    if (!input && !output) continue;
    const size_t index = static_cast<size_t>(std::stoul(key.substr(input ? 5 : 6)));
    if (index > (input ? n : 1)) {
      throw Error(At(source, s.line, "[" + key + "]"),
                  input ? "NumInputs=" + std::to_string(n) + " (line " +
                              std::to_string(num_inputs_entry.line) + ") has no input " +
                              std::to_string(index)
                        : std::string("only one output is supported"));
    }
  }
  std::vector<Variable> inputs;
  std::vector<std::vector<MembershipFunction>> input_mfs;
  std::map<std::string, size_t> input_names;
  for (size_t i = 0; i < n; ++i) {
    const Section* s = section("Input" + std::to_string(i + 1));
    if (s == nullptr) {
      throw Error(sys.Where(num_inputs_entry), "NumInputs=" + std::to_string(n) + " but no [Input" +
                                                   std::to_string(i + 1) + "] section");
    }
    inputs.push_back(ReadVariable(*s, source));
    const auto [it, fresh] = input_names.emplace(inputs.back().name, i);
    if (!fresh) {
      throw Error(inputs.back().name_where, "input name '" + inputs.back().name +
                                                "' is also the name of input " +
                                                std::to_string(it->second + 1));
    }
    // Every MF is checked, also those no rule uses.
    input_mfs.emplace_back();
    for (size_t j = 0; j < inputs[i].mfs.size(); ++j) {
      input_mfs[i].push_back(InputMf(inputs[i].mfs[j], inputs[i].mf_where[j]));
    }
  }
  const Section* output_section = section("Output1");
  if (output_section == nullptr) {
    throw Error(At(source, end_line, "[Output1]"), "missing section");
  }
  const Variable output = ReadVariable(*output_section, source);
  std::vector<std::vector<double>> out_rows;
  for (size_t k = 0; k < output.mfs.size(); ++k) {
    out_rows.push_back(OutputMf(output.mfs[k], n, output.mf_where[k]));
  }

  const Section* rules_section = section("Rules");
  if (rules_section == nullptr) throw Error(At(source, end_line, "[Rules]"), "missing section");
  const auto& lines = rules_section->rule_lines;
  if (lines.size() < num_rules) {
    throw Error(sys.Where(num_rules_entry), "NumRules=" + std::to_string(num_rules) +
                                                " but [Rules] holds " +
                                                std::to_string(lines.size()));
  }
  if (lines.size() > num_rules) {
    throw Error(At(source, lines[num_rules].first, "rule " + std::to_string(num_rules + 1)),
                "more rules than NumRules=" + std::to_string(num_rules) + " (line " +
                    std::to_string(num_rules_entry.line) + ")");
  }
  std::vector<Rule> rules;
  for (size_t r = 0; r < num_rules; ++r) {
    rules.push_back(ParseRule(lines[r].second,
                              At(source, lines[r].first, "rule " + std::to_string(r + 1)), inputs,
                              output));
  }
  return BuildModel(name, inputs, input_mfs, output, out_rows, rules, source);
}

FisImport ReadFisFile(const std::string& path) { return ReadFis(ReadFile(path), path); }

}  // namespace anfis::imex
