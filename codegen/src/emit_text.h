// Text helpers shared by the FDI emitter (emitter.cc) and the single-model emitter
// (model_emitter.cc), internal to codegen/: comment text that cannot end a comment early,
// max_digits10 numbers of the chosen scalar, initializer lists, the fast path's reciprocal check,
// hex hashes. One copy, so both generators print numbers and comments the same way.
#pragma once

#include <cinttypes>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "anfis/codegen/emitter.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/runtime/sugeno.h"
#include "anfis/runtime/sugeno_fast.h"

namespace anfis::codegen::internal {

// Text from models and configuration made safe for a // comment: a control character would end
// the comment (or a backslash at a line end continue it into the code).
inline std::string CommentText(const std::string& text) {
  std::string s = text;
  for (char& c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
    if (c == '\\') c = '/';
  }
  return s;
}

// `text` as // comment lines of at most `width` characters (words longer than that stay whole).
inline std::string CommentBlock(const std::string& text, std::size_t width = 100) {
  std::string out, line = "//";
  std::size_t pos = 0;
  const std::string t = CommentText(text);
  while (pos < t.size()) {
    const std::size_t start = t.find_first_not_of(' ', pos);
    if (start == std::string::npos) break;
    std::size_t end = t.find(' ', start);
    if (end == std::string::npos) end = t.size();
    const std::string word = t.substr(start, end - start);
    if (line.size() > 2 && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line = "//";
    }
    line += " " + word;
    pos = end;
  }
  return line.size() > 2 ? out + line + "\n" : out;
}

// A number of the chosen scalar type, printed with max_digits10 digits so it round-trips. A value
// the type cannot hold (a double beyond FLT_MAX in a float build) is an error, not "inf".
class NumberFormat {
 public:
  explicit NumberFormat(Scalar scalar) : scalar_(scalar) {}
  std::string operator()(double v) const {
    std::string s;
    if (scalar_ == Scalar::kFloat) {
      const float f = static_cast<float>(v);
      if (!std::isfinite(f)) {
        throw Error("emit --scalar float",
                    "the value " + FormatMaxDigits(v) + " is not a finite float");
      }
      s = FormatMaxDigits(f) + "f";
    } else {
      if (!std::isfinite(v)) throw Error("emit", "a value to emit is not finite");
      s = FormatMaxDigits(v);
    }
    // "1" -> "1.0" (or "1.0f") so that every literal is a floating-point literal.
    const bool has_point = s.find_first_of(".eEn") != std::string::npos;
    if (!has_point) {
      if (scalar_ == Scalar::kFloat)
        s.insert(s.size() - 1, ".0");
      else
        s += ".0";
    }
    return s;
  }
  Scalar scalar() const { return scalar_; }
  const char* type() const { return scalar_ == Scalar::kFloat ? "float" : "double"; }
  std::size_t size() const { return scalar_ == Scalar::kFloat ? sizeof(float) : sizeof(double); }

 private:
  Scalar scalar_;
};

// Items of an initializer list, `per_line` to a line, without trailing blanks.
inline std::string JoinItems(const std::vector<std::string>& items, std::size_t per_line) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    s += i % per_line == 0 ? "\n    " : " ";
    s += items[i];
    if (i + 1 < items.size()) s += ",";
  }
  return s;
}

inline std::string JoinNumbers(const double* v, std::size_t n, const NumberFormat& fmt,
                               int per_line) {
  std::vector<std::string> items;
  items.reserve(n);
  for (std::size_t i = 0; i < n; ++i) items.push_back(fmt(v[i]));
  return JoinItems(items, static_cast<std::size_t>(per_line));
}

// The interpreter's reciprocals (1.0 / scale, 1.0 / sigma) hold in the emitted scalar too: for
// float, every nearest float of a double reciprocal must be IsReciprocalOf the nearest float of
// its value, or the float build goes without them (e.g. a sigma below 1 / FLT_MAX).
inline bool ReciprocalsFit(const runtime::SugenoView<double>& v,
                           const runtime::SugenoReciprocals<double>& rec, Scalar scalar) {
  if (rec.inv_scales == nullptr || rec.inv_widths == nullptr) return false;
  // Double: the caller checked them (the FDI set's ObserverTableFits, ComputeSugenoReciprocals).
  if (scalar == Scalar::kDouble) return true;
  const auto fits = [](double inverse, double value) {
    const float f = static_cast<float>(inverse);
    return std::isfinite(f) && runtime::IsReciprocalOf(f, static_cast<float>(value));
  };
  for (std::size_t i = 0; i < v.num_inputs; ++i) {
    if (!fits(rec.inv_scales[i], v.input_scales[i])) return false;
  }
  for (std::size_t k = 0; k < runtime::SugenoNumMfs(v); ++k) {
    if (!fits(rec.inv_widths[k],
              v.mf_params[k * runtime::kMembershipParamStride + runtime::kMfWidth])) {
      return false;
    }
  }
  return true;
}

inline std::string Hex64(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

}  // namespace anfis::codegen::internal
