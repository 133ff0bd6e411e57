// MATLAB Fuzzy Logic Toolbox .fis files (also read by Octave's fuzzy-logic-toolkit): our static
// first-order Sugeno models written and read.
//
// What a file holds (one output, Type='sugeno'):
//   [System]   Name, Type='sugeno', Version=2.0, NumInputs=n, NumOutputs=1, NumRules=R,
//              AndMethod='prod' (eq. (12)), OrMethod, ImpMethod='prod', AggMethod='sum',
//              DefuzzMethod='wtaver' (eqs. (13), (15))
//   [InputI]   Name, Range=[lo hi], NumMFs=m, MFj='name':'gaussmf',[sigma c] (eq. (11), MATLAB's
//              parameter order) or 'gbellmf',[a b c]
//   [Output1]  Name, Range=[lo hi], NumMFs, MFk='name':'linear',[p_1 ... p_n q] (eq. (14), in
//              the inputs' own units) or 'constant',[q]
//   [Rules]    one line per rule, "j_1 j_2 ... j_n, k (weight) : 1" (1-based MF indices per input,
//              the output MF, the weight, 1 = AND)
// Blank lines and lines starting with '%' or '#' are comments.
//
// Writing: the model goes through imex::ToStaticModel (input scaling folded in, observer metadata
// dropped); what that leaves out is returned in FisExport::dropped and also written as '%' comment
// lines at the top of the file ('%', not '#': MATLAB's readfis skips only '%' lines, Octave's skips
// both). One linear output MF per rule; a grid model writes each input's own MFs and the rules in
// our grid order (sugeno.h, last input fastest), a scatter model writes num_rules MFs per input and
// rule r uses MF r everywhere. Every double is written with 17 significant digits ("%.17g",
// locale-independent), so a model with the identity scaling reads back bit for bit. Ranges: the
// inputs' from imex::ExportRanges (ExportOptions::input_ranges when given, else InputRanges);
// the output Range is the hull of the rule consequents over the box of input ranges (a bound of y
// for inputs inside the ranges, since y is a convex combination of them). Names cannot hold a quote
// (and Octave's readfis stops at a blank), so quotes and blanks in names are written as '_' and
// listed in `dropped`.
//
// Reading builds a valid kStatic model with the identity scaling, named after the system, the
// input variables and the output variable. Structure: rules that are every combination of one MF
// per input in our grid order give a Grid model; n inputs with R MFs each and rule r using MF r
// give a Scatter model (a file that fits both, with one input or one rule, gives a Grid: the two
// compute the same numbers); any other pattern gives a Scatter model with a copy of the MFs each
// rule uses (the same function), which FisImport::notes says. A file meaning anything we would
// compute differently is refused with Error(where = "file:line: field", what): other Type,
// AndMethod, ImpMethod, AggMethod or DefuzzMethod, more than one output, OR rules, NOT (negative)
// or "don't care" (zero) indices, hedges (fractional indices), weights other than 1, MF types other
// than gaussmf/gbellmf (inputs) and linear/constant (output), wrong parameter counts, indices out
// of range, missing sections or fields, malformed numbers (the whole token must parse). Accepted
// and not kept: MF names, Range lines (optional on reading), OrMethod, Version; ImpMethod and
// AggMethod may be absent (MATLAB's readfis then takes 'prod' and 'sum' for a sugeno system).
// Rule lines may be written with or without the comma, with any blanks around the marks.
//
// Everything is returned by value; nothing is kept between calls.
#pragma once

#include <string>
#include <vector>

#include "anfis/core/imex/static_model.h"
#include "anfis/core/model/anfis_model.h"

namespace anfis::imex {

struct FisExport {
  std::string text;                  // the whole .fis file
  std::vector<std::string> dropped;  // what the file does not hold (also its comment lines)
};

struct FisImport {
  AnfisModel model;                // valid, kStatic, identity scaling
  std::vector<std::string> notes;  // the partition found, and anything worth telling the user
};

// The .fis text of a valid model (throws Error for an invalid one, or when names cannot be told
// apart in the file).
FisExport WriteFis(const AnfisModel& model, const ExportOptions& options = {});
// WriteFis, then writes the text atomically (core/util/atomic_file.h); `path` is left as it was on
// any failure. Returns the export report.
FisExport WriteFisFile(const AnfisModel& model, const std::string& path,
                       const ExportOptions& options = {});

// Parses .fis text; `source` names it in errors (usually the path).
FisImport ReadFis(const std::string& text, const std::string& source);
// Reads and parses a .fis file.
FisImport ReadFisFile(const std::string& path);

}  // namespace anfis::imex
