#include "anfis/core/imex/fll_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "anfis/core/imex/static_model.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/core/util/version.h"
#include "anfis/runtime/sugeno.h"

namespace anfis::imex {

namespace {

using runtime::MembershipKind;

// Words fuzzylite 6.0's rule parser reads as structure or as a hedge: a variable or term named
// like one could not be used in a rule.
bool IsRuleKeyword(const std::string& s) {
  static const std::set<std::string> kKeywords = {"if",   "is",     "and",      "or",
                                                  "then", "with",   "any",      "extremely",
                                                  "not",  "seldom", "somewhat", "very"};
  return kKeywords.count(s) > 0;
}

bool IsHedge(const std::string& s) {
  return s == "any" || s == "extremely" || s == "not" || s == "seldom" || s == "somewhat" ||
         s == "very";
}

// The characters fuzzylite keeps in a name (Op::validName drops every other one).
bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.';
}

std::string Trim(const std::string& s) {
  const char* kSpace = " \t\r\f\v";
  const size_t begin = s.find_first_not_of(kSpace);
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(kSpace) - begin + 1);
}

std::vector<std::string> Words(const std::string& s) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const size_t begin = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > begin) words.push_back(s.substr(begin, i - begin));
  }
  return words;
}

// ---------------------------------------------------------------------------------------------
// Writing.

// A name fuzzylite keeps as it is and can use in rules, unique among `taken`.
std::string FllName(const std::string& name, std::set<std::string>* taken) {
  std::string base;
  for (char c : name) base += IsNameChar(c) ? c : '_';
  if (base.empty()) base = "unnamed";
  if (IsRuleKeyword(base)) base += '_';
  std::string candidate = base;
  for (int k = 2; taken->count(candidate) > 0; ++k) candidate = base + "_" + std::to_string(k);
  taken->insert(candidate);
  return candidate;
}

// A bound on y over the input box: y is a convex combination of the f_r (eq. (15)), and each
// linear f_r (eq. (14)) is bounded over the box by its values at the corners.
std::pair<double, double> OutputRange(const AnfisModel& m,
                                      const std::vector<std::pair<double, double>>& box) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (size_t r = 0; r < m.num_rules(); ++r) {
    double f_lo = m.constant(r), f_hi = m.constant(r);
    for (size_t i = 0; i < m.num_inputs(); ++i) {
      const double p = m.coefficient(r, i);
      f_lo += p * (p >= 0 ? box[i].first : box[i].second);
      f_hi += p * (p >= 0 ? box[i].second : box[i].first);
    }
    lo = std::min(lo, f_lo);
    hi = std::max(hi, f_hi);
  }
  return {lo, hi};
}

std::string Count(size_t k, const std::string& noun) {
  return std::to_string(k) + " " + noun + (k == 1 ? "" : "s");
}

std::string MfTerm(const MembershipFunction& mf, size_t j) {
  const std::string name = "term: mf" + std::to_string(j + 1);
  if (mf.kind == MembershipKind::kGaussian) {
    return name + " Gaussian " + FormatMaxDigits(mf.centre) + " " + FormatMaxDigits(mf.width);
  }
  return name + " Bell " + FormatMaxDigits(mf.centre) + " " + FormatMaxDigits(mf.width) + " " +
         FormatMaxDigits(mf.shape);
}

// ---------------------------------------------------------------------------------------------
// Reading.

struct Term {
  std::string name;
  size_t line = 0;
  bool linear = false;        // output terms: Linear (else Constant)
  MembershipFunction mf;      // input terms
  std::vector<double> coefs;  // output terms: Linear p_1 ... p_n q, or Constant q
};

struct Variable {
  std::string name;
  size_t line = 0;
  std::vector<Term> terms;
  std::map<std::string, size_t> term_index;
};

struct Rule {
  std::vector<size_t> terms;  // per input, index into the input's terms
  size_t output_term = 0;
  size_t line = 0;
};

class FllReader {
 public:
  explicit FllReader(std::string source) : source_(std::move(source)) {}

  FllImport Read(const std::string& text) {
    size_t line_no = 0;
    for (size_t pos = 0;;) {
      size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      std::string line = text.substr(pos, end - pos);
      ++line_no;
      const size_t hash = line.find('#');  // fuzzylite: '#' to the end of the line is a comment
      if (hash != std::string::npos) line.erase(hash);
      line = Trim(line);
      if (!line.empty()) Line(line, line_no);
      if (end == text.size()) break;
      pos = end + 1;
    }
    return Build();
  }

 private:
  enum class Block { kNone, kInput, kOutput, kRules };

  [[noreturn]] void Fail(size_t line, const std::string& field, const std::string& what) const {
    std::string where = source_;
    if (line > 0) where += ":" + std::to_string(line);
    if (!field.empty()) where += ": " + field;
    throw Error(where, what);
  }

  void Line(const std::string& line, size_t no) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) Fail(no, "", "expected 'key: value', found '" + line + "'");
    const std::string key = Trim(line.substr(0, colon));
    const std::string value = Trim(line.substr(colon + 1));
    if (key == "Engine") {
      if (engine_line_ > 0) {
        Fail(no, key,
             "a second Engine line (the first is line " + std::to_string(engine_line_) + ")");
      }
      engine_line_ = no;
      engine_name_ = value;
    } else if (key == "description" && block_ == Block::kNone) {
      // The engine's description: free text, not part of the model.
    } else if (key == "InputVariable" || key == "OutputVariable") {
      if (rule_block_line_ > 0) {
        Fail(no, key, "declared after the RuleBlock; fuzzylite resolves rules as it reads them");
      }
      Variable var;
      var.name = CheckName(value, no, key);
      var.line = no;
      if (key == "InputVariable") {
        inputs_.push_back(var);
        block_ = Block::kInput;
      } else {
        if (has_output_) {
          Fail(no, key,
               "a second output variable ('" + value + "', the first is '" + output_.name +
                   "' at line " + std::to_string(output_.line) + "); only one output is supported");
        }
        has_output_ = true;
        output_ = var;
        block_ = Block::kOutput;
      }
    } else if (key == "RuleBlock") {
      if (rule_block_line_ > 0) {
        Fail(no, key,
             "a second RuleBlock (the first is at line " + std::to_string(rule_block_line_) +
                 "); only one is supported");
      }
      rule_block_line_ = no;
      block_ = Block::kRules;
    } else if (block_ == Block::kInput) {
      InputKey(key, value, no);
    } else if (block_ == Block::kOutput) {
      OutputKey(key, value, no);
    } else if (block_ == Block::kRules) {
      RuleKey(key, value, no);
    } else {
      Fail(no, key, "'" + key + "' outside any InputVariable, OutputVariable or RuleBlock");
    }
  }

  // A variable name as fuzzylite would keep it and could use in a rule, unique in the engine.
  std::string CheckName(const std::string& name, size_t no, const std::string& field) const {
    if (name.empty()) Fail(no, field, "missing name");
    for (char c : name) {
      if (!IsNameChar(c)) {
        Fail(no, field,
             "name '" + name + "' has characters fuzzylite drops from names (it keeps " +
                 "letters, digits, '_' and '.')");
      }
    }
    if (IsRuleKeyword(name)) Fail(no, field, "name '" + name + "' is a fuzzylite rule keyword");
    for (const Variable& v : inputs_) {
      if (v.name == name) Fail(no, field, "duplicate variable name '" + name + "'");
    }
    if (has_output_ && output_.name == name) {
      Fail(no, field, "duplicate variable name '" + name + "'");
    }
    return name;
  }

  bool Bool(const std::string& value, size_t no, const std::string& key) const {
    if (value == "true") return true;
    if (value == "false") return false;
    Fail(no, key, "expected true or false, found '" + value + "'");
  }

  double Number(const std::string& token, size_t no, const std::string& key, bool finite) const {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || end != token.c_str() + token.size()) {
      Fail(no, key, "expected a number, found '" + token + "'");
    }
    if (finite && !std::isfinite(v)) Fail(no, key, "expected a finite number, found " + token);
    return v;
  }

  void Range(const std::string& value, size_t no) const {
    const std::vector<std::string> words = Words(value);
    if (words.size() != 2) Fail(no, "range", "expected 'range: minimum maximum'");
    Number(words[0], no, "range", false);
    Number(words[1], no, "range", false);
  }

  // Parses "name Type parameters..." into a term of `var`.
  void AddTerm(Variable* var, const std::string& value, size_t no, bool output) const {
    const std::vector<std::string> words = Words(value);
    if (words.size() < 2) Fail(no, "term", "expected 'term: name Type parameters...'");
    Term term;
    term.name = words[0];
    term.line = no;
    for (char c : term.name) {
      if (!IsNameChar(c)) {
        Fail(no, "term", "term name '" + term.name + "' has characters fuzzylite drops from names");
      }
    }
    if (IsRuleKeyword(term.name)) {
      Fail(no, "term", "term name '" + term.name + "' is a fuzzylite rule keyword");
    }
    if (var->term_index.count(term.name) > 0) {
      Fail(no, "term", "duplicate term '" + term.name + "' in variable '" + var->name + "'");
    }
    const std::string& type = words[1];
    std::vector<double> p;
    for (size_t k = 2; k < words.size(); ++k) p.push_back(Number(words[k], no, "term", true));
    const std::string what = type + " term '" + term.name + "'";
    if (!output && (type == "Gaussian" || type == "Bell")) {
      const size_t count = type == "Gaussian" ? 2 : 3;
      // A height other than 1 scales the rule's firing strength like a rule weight.
      if (p.size() == count + 1 && p.back() != 1.0) {
        Fail(no, "term",
             what + " has height " + FormatMaxDigits(p.back()) + "; only height 1 is supported");
      }
      if (p.size() != count && p.size() != count + 1) {
        Fail(no, "term",
             what + " needs " + std::to_string(count) + " parameters (" +
                 (count == 2 ? "mean standardDeviation" : "center width slope") + "), found " +
                 std::to_string(p.size()));
      }
      if (!(p[1] > 0))
        Fail(no, "term", what + ": the width must be > 0, found " + FormatMaxDigits(p[1]));
      if (count == 3 && !(p[2] > 0)) {
        Fail(no, "term", what + ": the slope must be > 0, found " + FormatMaxDigits(p[2]));
      }
      term.mf = count == 2 ? MembershipFunction::Gaussian(p[0], p[1])
                           : MembershipFunction::Bell(p[1], p[2], p[0]);
    } else if (output && (type == "Linear" || type == "Constant")) {
      term.linear = type == "Linear";
      if (!term.linear && p.size() != 1) {
        Fail(no, "term", what + " needs 1 parameter, found " + std::to_string(p.size()));
      }
      term.coefs = p;  // the Linear count needs every input variable: checked in Build()
    } else {
      Fail(no, "term",
           "unsupported term type '" + type + "' in " + (output ? "output" : "input") +
               " variable '" + var->name + "' (expected " +
               (output ? "Linear or Constant" : "Gaussian or Bell") + ")");
    }
    var->term_index[term.name] = var->terms.size();
    var->terms.push_back(term);
  }

  void InputKey(const std::string& key, const std::string& value, size_t no) {
    Variable& var = inputs_.back();
    if (key == "description") {
    } else if (key == "enabled") {
      if (!Bool(value, no, key)) Fail(no, key, "a disabled input variable is not supported");
    } else if (key == "range") {
      Range(value, no);
    } else if (key == "lock-range") {
      if (Bool(value, no, key)) {
        Fail(no, key, "a locked range clamps the input, which the model does not do");
      }
    } else if (key == "term") {
      AddTerm(&var, value, no, false);
    } else {
      Fail(no, key, "unknown key '" + key + "' in InputVariable '" + var.name + "'");
    }
  }

  void OutputKey(const std::string& key, const std::string& value, size_t no) {
    if (key == "description") {
    } else if (key == "enabled") {
      if (!Bool(value, no, key)) Fail(no, key, "a disabled output variable is not supported");
    } else if (key == "range") {
      Range(value, no);
    } else if (key == "lock-range") {
      if (Bool(value, no, key)) {
        Fail(no, key, "a locked range clamps the output, which the model does not do");
      }
    } else if (key == "aggregation" || key == "accumulation") {  // "accumulation": fuzzylite 5
      if (value != "none") {
        Fail(no, key,
             key + " '" + value + "' is not supported; expected none (every rule's " +
                 "output enters the weighted average of eq. (15) on its own)");
      }
    } else if (key == "defuzzifier") {
      const std::vector<std::string> words = Words(value);
      const bool ok = !words.empty() && words.size() <= 2 && words[0] == "WeightedAverage" &&
                      (words.size() == 1 || words[1] == "TakagiSugeno" || words[1] == "Automatic");
      if (!ok) {
        Fail(no, key,
             "defuzzifier '" + value + "' is not supported; expected WeightedAverage " +
                 "TakagiSugeno (eqs. (13)-(15))");
      }
      defuzzifier_line_ = no;
    } else if (key == "default") {
      const double v = Number(value, no, key, false);
      if (!std::isnan(v)) {
        notes_.push_back("default: " + value + " not kept: fuzzylite uses it only when no rule " +
                         "fires, and eq. (13) in log space always has a firing rule");
      }
    } else if (key == "lock-previous" || key == "lock-valid") {
      if (Bool(value, no, key)) {
        notes_.push_back(key + ": true not kept: fuzzylite uses it only when no rule fires, " +
                         "and eq. (13) in log space always has a firing rule");
      }
    } else if (key == "term") {
      AddTerm(&output_, value, no, true);
    } else {
      Fail(no, key, "unknown key '" + key + "' in OutputVariable '" + output_.name + "'");
    }
  }

  void RuleKey(const std::string& key, const std::string& value, size_t no) {
    const std::vector<std::string> words = Words(value);
    if (key == "description") {
    } else if (key == "enabled") {
      if (!Bool(value, no, key)) Fail(no, key, "a disabled RuleBlock is not supported");
    } else if (key == "conjunction") {
      if (value != "AlgebraicProduct" && value != "none") {
        Fail(no, key,
             "conjunction '" + value + "' is not supported; expected AlgebraicProduct " +
                 "(the product T-norm of eq. (12))");
      }
      conjunction_ = value;
      conjunction_line_ = no;
    } else if (key == "disjunction" || key == "implication") {
      // Neither enters a TakagiSugeno weighted average without OR (refused in rules): fuzzylite's
      // WeightedAverage takes each rule's activation degree and the value of its Linear term.
      if (words.size() != 1) Fail(no, key, "expected one name, found '" + value + "'");
    } else if (key == "activation") {
      if (value != "General") {
        Fail(no, key,
             "activation '" + value + "' is not supported; expected General (every " +
                 "rule contributes)");
      }
    } else if (key == "rule") {
      ParseRule(words, no);
    } else {
      Fail(no, key, "unknown key '" + key + "' in the RuleBlock");
    }
  }

  // "var is term" at words[p...]; returns the term's index in `var` and advances p past it.
  size_t Proposition(const std::vector<std::string>& words, size_t* p, const Variable& var,
                     size_t no) const {
    if (*p + 1 >= words.size() || words[*p + 1] != "is") {
      Fail(no, "rule", "expected 'is' after '" + var.name + "'");
    }
    if (*p + 2 >= words.size()) Fail(no, "rule", "expected a term after '" + var.name + " is'");
    const std::string& term = words[*p + 2];
    if (IsHedge(term)) {
      Fail(no, "rule", "hedge '" + term + "' is not supported (only 'variable is term')");
    }
    const auto it = var.term_index.find(term);
    if (it == var.term_index.end()) {
      Fail(no, "rule", "unknown term '" + term + "' of variable '" + var.name + "'");
    }
    *p += 3;
    return it->second;
  }

  void ParseRule(const std::vector<std::string>& words, size_t no) {
    for (const std::string& w : words) {
      if (w.find_first_of("()") != std::string::npos) {
        Fail(no, "rule", "parentheses are not supported (a rule is a plain AND of propositions)");
      }
    }
    if (words.empty() || words[0] != "if") Fail(no, "rule", "expected 'if ... then ...'");
    const size_t n = inputs_.size();
    Rule rule;
    rule.line = no;
    std::vector<bool> seen(n, false);
    rule.terms.assign(n, 0);
    size_t p = 1;
    for (;;) {
      if (p >= words.size()) Fail(no, "rule", "expected 'then'");
      size_t i = 0;
      while (i < n && inputs_[i].name != words[p]) ++i;
      if (i == n) {
        if (has_output_ && words[p] == output_.name) {
          Fail(no, "rule", "the output variable '" + words[p] + "' in the antecedent");
        }
        Fail(no, "rule", "unknown input variable '" + words[p] + "'");
      }
      if (seen[i]) Fail(no, "rule", "input variable '" + words[p] + "' appears twice");
      seen[i] = true;
      rule.terms[i] = Proposition(words, &p, inputs_[i], no);
      if (p >= words.size()) Fail(no, "rule", "expected 'then'");
      if (words[p] == "then") break;
      if (words[p] == "or") {
        Fail(no, "rule", "OR is not supported (rules are ANDs: the product of eq. (12))");
      }
      if (words[p] != "and") Fail(no, "rule", "expected 'and' or 'then', found '" + words[p] + "'");
      ++p;
    }
    ++p;  // past "then"
    for (size_t i = 0; i < n; ++i) {
      if (!seen[i]) {
        Fail(no, "rule",
             "input variable '" + inputs_[i].name + "' is missing (a don't-care); " +
                 "every rule takes one term of every input");
      }
    }
    if (p >= words.size()) Fail(no, "rule", "expected a consequent after 'then'");
    if (!has_output_ || words[p] != output_.name) {
      Fail(no, "rule", "unknown output variable '" + words[p] + "'");
    }
    rule.output_term = Proposition(words, &p, output_, no);
    if (p < words.size() && words[p] == "and") {
      Fail(no, "rule", "more than one consequent; only one output is supported");
    }
    if (p < words.size() && words[p] == "with") {
      if (p + 1 >= words.size()) Fail(no, "rule", "expected a weight after 'with'");
      const double weight = Number(words[p + 1], no, "rule", false);
      if (weight != 1.0) {
        Fail(no, "rule", "rule weight " + words[p + 1] + " is not supported; only 1 is");
      }
      p += 2;
    }
    if (p < words.size()) Fail(no, "rule", "unexpected '" + words[p] + "'");
    rules_.push_back(rule);
  }

  FllImport Build() {
    if (inputs_.empty()) Fail(0, "", "no InputVariable section");
    if (!has_output_) Fail(0, "", "no OutputVariable section");
    if (rule_block_line_ == 0) Fail(0, "", "no RuleBlock section");
    const size_t n = inputs_.size();
    for (const Variable& v : inputs_) {
      if (v.terms.empty()) Fail(v.line, "InputVariable", "'" + v.name + "' has no terms");
    }
    if (defuzzifier_line_ == 0) {
      Fail(output_.line, "defuzzifier",
           "missing; expected 'defuzzifier: WeightedAverage " + std::string("TakagiSugeno'"));
    }
    if (n > 1 && conjunction_ != "AlgebraicProduct") {
      Fail(conjunction_line_ > 0 ? conjunction_line_ : rule_block_line_, "conjunction",
           "rules of several inputs need 'conjunction: AlgebraicProduct' (eq. (12))");
    }
    for (const Term& t : output_.terms) {
      if (t.linear && t.coefs.size() != n + 1) {
        Fail(t.line, "term",
             "Linear term '" + t.name + "' has " + std::to_string(t.coefs.size()) +
                 " coefficients; expected " + std::to_string(n + 1) +
                 " (one per input variable, then the constant)");
      }
    }
    if (rules_.empty()) Fail(rule_block_line_, "rule", "the RuleBlock has no rules");
    if (engine_name_.empty()) {
      engine_name_ = "fll_model";
      notes_.push_back("the engine has no name; the model is named 'fll_model'");
    }
    for (char c : engine_name_) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        Fail(engine_line_, "Engine", "the name has control characters");
      }
    }

    const size_t num_rules = rules_.size();
    std::vector<size_t> counts(n);
    for (size_t i = 0; i < n; ++i) counts[i] = inputs_[i].terms.size();
    bool grid = runtime::GridNumRules(counts.data(), n) == num_rules;
    bool scatter = true;
    for (size_t r = 0; r < num_rules; ++r) {
      for (size_t i = 0; i < n; ++i) {
        grid = grid && rules_[r].terms[i] == runtime::GridRuleMf(counts.data(), n, r, i);
        scatter = scatter && counts[i] == num_rules && rules_[r].terms[i] == r;
      }
    }
    std::vector<ModelInput> model_inputs;
    for (const Variable& v : inputs_) model_inputs.push_back(ModelInput{v.name, "", 0});
    FllImport out{grid ? AnfisModel::Grid(model_inputs, counts)
                       : AnfisModel::Scatter(model_inputs, num_rules),
                  notes_};
    AnfisModel& m = out.model;
    for (size_t i = 0; i < n; ++i) {
      if (grid) {
        for (size_t j = 0; j < counts[i]; ++j) m.set_mf(i, j, inputs_[i].terms[j].mf);
      } else {
        for (size_t r = 0; r < num_rules; ++r) {
          m.set_mf(i, r, inputs_[i].terms[rules_[r].terms[i]].mf);
        }
      }
    }
    if (!grid && !scatter) {
      out.notes.push_back(
          "the rules are neither every combination of one term per input in grid order (last "
          "input fastest) nor rule r taking term r of every input: built a scatter model of " +
          std::to_string(num_rules) + " rules with a copy of the terms each rule uses (same " +
          "function)");
    }
    std::vector<bool> used(output_.terms.size(), false);
    for (size_t r = 0; r < num_rules; ++r) {
      const Term& t = output_.terms[rules_[r].output_term];
      used[rules_[r].output_term] = true;
      std::vector<double> p(n, 0.0);
      if (t.linear) std::copy(t.coefs.begin(), t.coefs.begin() + static_cast<long>(n), p.begin());
      m.set_consequent(r, p, t.coefs.back());
    }
    for (size_t k = 0; k < used.size(); ++k) {
      if (!used[k]) {
        out.notes.push_back("output term '" + output_.terms[k].name + "' (line " +
                            std::to_string(output_.terms[k].line) + ") is used by no rule");
      }
    }
    m.set_name(engine_name_);
    m.set_output(output_.name);
    m.set_kind(ModelKind::kStatic);
    if (const auto problem = m.FindProblem()) {
      throw Error(source_,
                  "the imported model is invalid at " + problem->path + ": " + problem->what);
    }
    return out;
  }

  std::string source_;
  Block block_ = Block::kNone;
  size_t engine_line_ = 0;
  std::string engine_name_;
  std::vector<Variable> inputs_;
  bool has_output_ = false;
  Variable output_;
  size_t defuzzifier_line_ = 0;
  size_t rule_block_line_ = 0;
  std::string conjunction_;
  size_t conjunction_line_ = 0;
  std::vector<Rule> rules_;
  std::vector<std::string> notes_;
};

}  // namespace

FllExport WriteFll(const AnfisModel& model, const ExportOptions& options) {
  StaticModel s = ToStaticModel(model);
  const AnfisModel& m = s.model;
  FllExport out;
  out.dropped = std::move(s.dropped);
  const size_t n = m.num_inputs();

  std::set<std::string> taken;
  std::vector<std::string> names;
  for (size_t i = 0; i <= n; ++i) {
    const std::string& original = i < n ? m.inputs()[i].name : m.output();
    names.push_back(FllName(original, &taken));
    if (names.back() != original) {
      out.dropped.push_back((i < n ? "input name \"" : "output name \"") + original +
                            "\": written as \"" + names.back() +
                            "\" (fuzzylite names keep letters, digits, '_' and '.' only)");
    }
  }
  std::string engine;
  for (char c : m.name()) engine += c == '#' ? '_' : c;  // '#' would start a comment
  engine = Trim(engine);
  if (engine.empty()) engine = "anfis";
  if (engine != m.name()) {
    out.dropped.push_back("model name \"" + m.name() + "\": written as \"" + engine + "\"");
  }

  const auto ranges = ExportRanges(m, options);
  const auto y_range = OutputRange(m, ranges);
  std::string t = "# fuzzylite 6.0 FLL written by anfis " + std::string(Version()) + "\n";
  for (const std::string& d : out.dropped) {
    std::string line = d;
    for (char& c : line) c = c == '\n' || c == '\r' ? ' ' : c;
    t += "# left out: " + line + "\n";
  }
  t += "Engine: " + engine + "\n";
  t += "description: first-order Takagi-Sugeno (ANFIS) model, " + Count(n, "input") + ", " +
       Count(m.num_rules(), "rule") + "\n";
  for (size_t i = 0; i < n; ++i) {
    t += "InputVariable: " + names[i] + "\n";
    t += "  enabled: true\n";
    t += "  range: " + FormatMaxDigits(ranges[i].first) + " " + FormatMaxDigits(ranges[i].second) +
         "\n";
    t += "  lock-range: false\n";
    for (size_t j = 0; j < m.mf_count(i); ++j) t += "  " + MfTerm(m.mf(i, j), j) + "\n";
  }
  t += "OutputVariable: " + names[n] + "\n";
  t += "  enabled: true\n";
  t += "  range: " + FormatMaxDigits(y_range.first) + " " + FormatMaxDigits(y_range.second) + "\n";
  t += "  lock-range: false\n";
  t += "  aggregation: none\n";
  t += "  defuzzifier: WeightedAverage TakagiSugeno\n";
  t += "  default: nan\n";
  t += "  lock-previous: false\n";
  for (size_t r = 0; r < m.num_rules(); ++r) {
    t += "  term: r" + std::to_string(r + 1) + " Linear";
    for (size_t i = 0; i < n; ++i) t += " " + FormatMaxDigits(m.coefficient(r, i));
    t += " " + FormatMaxDigits(m.constant(r)) + "\n";
  }
  t += "RuleBlock: rules\n";
  t += "  enabled: true\n";
  t += "  conjunction: AlgebraicProduct\n";
  t += "  disjunction: none\n";
  t += "  implication: none\n";
  t += "  activation: General\n";
  for (size_t r = 0; r < m.num_rules(); ++r) {
    t += "  rule: if";
    for (size_t i = 0; i < n; ++i) {
      t +=
          std::string(i ? " and " : " ") + names[i] + " is mf" + std::to_string(m.RuleMf(r, i) + 1);
    }
    t += " then " + names[n] + " is r" + std::to_string(r + 1) + "\n";
  }
  out.text = std::move(t);
  return out;
}

FllExport WriteFllFile(const AnfisModel& model, const std::string& path,
                       const ExportOptions& options) {
  FllExport out = WriteFll(model, options);
  WriteFileAtomically(path, out.text);
  return out;
}

FllImport ReadFll(const std::string& text, const std::string& source) {
  return FllReader(source).Read(text);
}

FllImport ReadFllFile(const std::string& path) { return ReadFll(ReadFile(path), path); }

}  // namespace anfis::imex
