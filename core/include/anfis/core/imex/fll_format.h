// fuzzylite FLL (the text format of fuzzylite 6.0, Debian's libfuzzylite-dev) written and read
// for first-order Sugeno models: one TakagiSugeno engine computing eqs. (10)-(15).
//
// What is written (and the only thing read back):
//   Engine: <model name>            InputVariable: <input>, one per input, in model order
//     term: <name> Gaussian c sigma   (eq. (11): exp(-(x - c)^2 / (2 sigma^2)))
//     term: <name> Bell c a b         (1 / (1 + |(x - c) / a|^(2 b)): our bell, fuzzylite's
//                                      "center width slope")
//   OutputVariable: <output>        aggregation none, defuzzifier WeightedAverage TakagiSugeno
//     term: r<k> Linear p_1 ... p_n q (eq. (14); coefficients in the order of the engine's input
//                                      variables, then the constant; read also: Constant q)
//   RuleBlock                       conjunction AlgebraicProduct (eq. (12)), activation General
//     rule: if <in_1> is <mf> and ... and <in_n> is <mf> then <output> is r<k>  [with 1.0]
// fuzzylite's WeightedAverage of a TakagiSugeno output is sum_r w_r f_r / sum_r w_r with w_r the
// AlgebraicProduct of the rule's memberships: eqs. (13)-(15). Every number is written with 17
// significant digits, so a model with the identity scaling round-trips bit for bit.
// Input ranges come from ExportRanges (static_model.h); fuzzylite does not use them to evaluate.
//
// Export goes through ToStaticModel() (static_model.h): the input scaling is folded into the
// parameters, observer structure and provenance are left out, and names are made ones fuzzylite
// keeps as they are (letters, digits, '_' and '.', no rule keyword). Everything left out or
// renamed is listed in FllExport::dropped and written as '#' comment lines at the top.
//
// Import builds a valid kStatic model with identity scaling, inputs named after the input
// variables, the output after the output variable and the model after the engine. Rules that are
// every combination of one term per input in our grid order (last input fastest) give a grid
// model; rule r using term r on every input (with exactly num_rules terms each) a scatter model;
// any other pattern a scatter model with copies of the terms each rule uses, which FllImport::notes
// says (a model that is both, with one input or one rule, comes back as a grid). Ranges,
// descriptions, default and lock-previous do not change the function and are not kept. Anything
// that would make fuzzylite compute something else is refused with an Error at
// "<source>:<line>: <field>" (e.g. "m.fll:14: rule"): other term types or heights, hedges
// (not, very, ...), OR, rule weights other than 1, other conjunctions, defuzzifiers, aggregations
// or activations, locked ranges, disabled variables or rule blocks, a second output variable or
// rule block, a rule naming an unknown variable or term or leaving an input out, a malformed
// number. A missing section is reported at "<source>".
//
// Memory: plain values; nothing is kept between calls.
#pragma once

#include <string>
#include <vector>

#include "anfis/core/imex/static_model.h"
#include "anfis/core/model/anfis_model.h"

namespace anfis::imex {

struct FllExport {
  std::string text;                  // the whole .fll file
  std::vector<std::string> dropped;  // one line per thing left out or renamed (export report)
};

// The FLL text of a valid model (throws Error for an invalid one).
FllExport WriteFll(const AnfisModel& model, const ExportOptions& options = {});
// Writes WriteFll(model).text to `path` atomically; returns the same report.
FllExport WriteFllFile(const AnfisModel& model, const std::string& path,
                       const ExportOptions& options = {});

struct FllImport {
  AnfisModel model;                // kStatic, identity scaling, validated
  std::vector<std::string> notes;  // import report: how the file was mapped, if not one to one
};

// Parses FLL text; `source` names it in errors (usually the path).
FllImport ReadFll(const std::string& text, const std::string& source);
// Reads and parses an .fll file.
FllImport ReadFllFile(const std::string& path);

}  // namespace anfis::imex
