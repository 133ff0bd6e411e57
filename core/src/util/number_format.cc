#include "anfis/core/util/number_format.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <system_error>

#include "anfis/core/util/error.h"

namespace anfis {

namespace {

constexpr int kMaxFixedDecimals = 60;
constexpr int kMaxSignificantDigits = 40;
// The widest text: the fixed form of -DBL_MAX (309 integer digits), the point and 60 decimals.
constexpr std::size_t kBufferSize = 400;

template <typename... Format>
std::string ToChars(double v, Format... format) {
  char buffer[kBufferSize];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, v, format...);
  ANFIS_CHECK(r.ec == std::errc()) << "cannot format a number";
  return std::string(buffer, r.ptr);
}

}  // namespace

std::string FormatShortest(double v) { return ToChars(v); }

std::string FormatFixedPrintf(double v, int decimals) {
  ANFIS_CHECK(decimals >= 0 && decimals <= kMaxFixedDecimals)
      << "decimals " << decimals << " not in 0.." << kMaxFixedDecimals;
  return ToChars(v, std::chars_format::fixed, decimals);
}

std::string FormatFixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  std::string text = FormatFixedPrintf(v, decimals);
  // "-0.0000" reads as a sign that is not there.
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

std::string FormatSignificant(double v, int digits) {
  ANFIS_CHECK(digits >= 1 && digits <= kMaxSignificantDigits)
      << "significant digits " << digits << " not in 1.." << kMaxSignificantDigits;
  return ToChars(v, std::chars_format::general, digits);
}

std::string FormatScientific(double v, int decimals) {
  ANFIS_CHECK(decimals >= 0 && decimals <= kMaxSignificantDigits)
      << "decimals " << decimals << " not in 0.." << kMaxSignificantDigits;
  return ToChars(v, std::chars_format::scientific, decimals);
}

std::string FormatMaxDigits(double v) {
  return FormatSignificant(v, std::numeric_limits<double>::max_digits10);
}

std::string FormatMaxDigits(float v) {
  return FormatSignificant(static_cast<double>(v), std::numeric_limits<float>::max_digits10);
}

std::string FormatJsonNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return nlohmann::ordered_json(v).dump();
}

std::string PadLeft(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

}  // namespace anfis
