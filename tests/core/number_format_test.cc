#include "anfis/core/util/number_format.h"

#include <gtest/gtest.h>

#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <locale>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "anfis/core/util/error.h"

namespace anfis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double FromBits(std::uint64_t bits) {
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

std::uint64_t Bits(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

// Reads text back with std::from_chars (locale independent, as our readers do).
double ReadBack(const std::string& text) {
  double v = 0.0;
  const std::from_chars_result r = std::from_chars(text.data(), text.data() + text.size(), v);
  EXPECT_EQ(r.ec, std::errc()) << text;
  EXPECT_EQ(r.ptr, text.data() + text.size()) << text;
  return v;
}

std::string Printf(const char* format, int precision, double v) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, precision, v);
  return buffer;
}

// Finite doubles of every kind: random bit patterns (all exponents), subnormals, extremes,
// signed zeros, short decimals, halfway cases of fixed rounding.
std::vector<double> Samples() {
  std::vector<double> v = {0.0,
                           -0.0,
                           1.0,
                           -1.0,
                           0.1,
                           1.0 / 3.0,
                           2.5,
                           0.125,
                           2.675,
                           1e21,
                           1e-5,
                           123456789012345678.0,
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min(),
                           std::nextafter(std::numeric_limits<double>::min(), 0.0),
                           std::numeric_limits<double>::epsilon(),
                           std::nextafter(1.0, 2.0),
                           std::nextafter(1.0, 0.0)};
  std::mt19937_64 rng(20261221);
  for (int i = 0; i < 20000; ++i) {
    const double x = FromBits(rng());
    if (std::isfinite(x)) v.push_back(x);
  }
  std::uniform_int_distribution<std::uint64_t> mantissa(1, (std::uint64_t{1} << 52) - 1);
  for (int i = 0; i < 2000; ++i) v.push_back(FromBits(mantissa(rng)));  // subnormals
  std::uniform_real_distribution<double> plain(-1e4, 1e4);
  for (int i = 0; i < 5000; ++i) v.push_back(plain(rng));
  return v;
}

TEST(FormatShortestTest, ExamplesOfTheContract) {
  EXPECT_EQ(FormatShortest(0.1), "0.1");
  EXPECT_EQ(FormatShortest(100.0), "100");
  EXPECT_EQ(FormatShortest(1e21), "1e+21");
  EXPECT_EQ(FormatShortest(1e-5), "1e-05");
  EXPECT_EQ(FormatShortest(5e-324), "5e-324");
  EXPECT_EQ(FormatShortest(-0.0), "-0");
  EXPECT_EQ(FormatShortest(0.0), "0");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::max()), "1.7976931348623157e+308");
}

TEST(FormatShortestTest, RoundTripsEveryBitPatternIncludingSubnormalsAndNegativeZero) {
  for (double v : Samples()) {
    const std::string text = FormatShortest(v);
    ASSERT_EQ(Bits(ReadBack(text)), Bits(v)) << text;
    // Shortest: one digit fewer (the max_digits10 form cut down) does not always read back, but
    // the text is never longer than the 17-digit form.
    ASSERT_LE(text.size(), FormatMaxDigits(v).size() + 1) << text;
  }
}

TEST(FormatMaxDigitsTest, IsPrintf17gAndRoundTrips) {
  EXPECT_EQ(FormatMaxDigits(0.1), "0.10000000000000001");
  EXPECT_EQ(FormatMaxDigits(1.0), "1");
  EXPECT_EQ(FormatMaxDigits(-0.0), "-0");
  for (double v : Samples()) {
    const std::string text = FormatMaxDigits(v);
    ASSERT_EQ(text, Printf("%.*g", 17, v));
    ASSERT_EQ(Bits(ReadBack(text)), Bits(v)) << text;
  }
}

TEST(FormatMaxDigitsTest, FloatIsPrintf9gOfTheFloatAndRoundTripsAsFloat) {
  EXPECT_EQ(FormatMaxDigits(0.1f), "0.100000001");
  EXPECT_EQ(FormatMaxDigits(1.0f), "1");
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const auto bits = static_cast<std::uint32_t>(rng());
    float f;
    std::memcpy(&f, &bits, sizeof f);
    if (!std::isfinite(f)) continue;
    const std::string text = FormatMaxDigits(f);
    ASSERT_EQ(text, Printf("%.*g", 9, static_cast<double>(f)));
    float back = 0.0f;
    const std::from_chars_result r = std::from_chars(text.data(), text.data() + text.size(), back);
    ASSERT_EQ(r.ec, std::errc()) << text;
    ASSERT_EQ(std::memcmp(&back, &f, sizeof f), 0) << text;
  }
}

TEST(FormatFixedTest, RoundsTheExactBinaryValueHalfToEven) {
  EXPECT_EQ(FormatFixed(0.0123456, 4), "0.0123");
  EXPECT_EQ(FormatFixed(1234.5, 1), "1234.5");
  EXPECT_EQ(FormatFixed(2.5, 0), "2");
  EXPECT_EQ(FormatFixed(3.5, 0), "4");
  EXPECT_EQ(FormatFixed(0.125, 2), "0.12");  // exact tie: to even
  EXPECT_EQ(FormatFixed(0.375, 2), "0.38");  // exact tie: to even
  EXPECT_EQ(FormatFixed(2.675, 2), "2.67");  // 2.67499999999999982236431605997495353221893310546875
  EXPECT_EQ(FormatFixed(1.005, 2), "1.00");  // 1.00499999999999989341858963598497211933135986328125
  EXPECT_EQ(FormatFixed(0.45, 1),
            "0.5");  // 0.450000000000000011102230246251565404236316680908203125
  EXPECT_EQ(FormatFixed(9.995, 2), "9.99");
  EXPECT_EQ(FormatFixed(9.9951, 2), "10.00");
  EXPECT_EQ(FormatFixed(-0.25, 2), "-0.25");
  EXPECT_EQ(FormatFixed(1e20, 2), "100000000000000000000.00");
  EXPECT_EQ(FormatFixed(5e-324, 3), "0.000");
}

TEST(FormatFixedTest, ZeroHasNoSignButFixedPrintfKeepsIt) {
  EXPECT_EQ(FormatFixed(-1e-9, 4), "0.0000");
  EXPECT_EQ(FormatFixed(-0.0, 1), "0.0");
  EXPECT_EQ(FormatFixed(-0.4, 0), "0");
  EXPECT_EQ(FormatFixedPrintf(-1e-9, 4), "-0.0000");
  EXPECT_EQ(FormatFixedPrintf(-0.0, 1), "-0.0");
  EXPECT_EQ(FormatFixedPrintf(-0.4, 0), "-0");
}

TEST(FormatFixedTest, FixedPrintfIsPrintfAndFixedDiffersOnlyInTheSignOfZero) {
  for (double v : Samples()) {
    if (std::fabs(v) > 1e30) continue;  // keep the strings short; the extremes are below
    for (int n : {0, 1, 2, 3, 4, 6, 17}) {
      const std::string printf_text = Printf("%.*f", n, v);
      ASSERT_EQ(FormatFixedPrintf(v, n), printf_text) << v;
      const bool negative_zero =
          printf_text[0] == '-' && printf_text.find_first_not_of("-0.") == std::string::npos;
      ASSERT_EQ(FormatFixed(v, n), negative_zero ? printf_text.substr(1) : printf_text);
    }
  }
  const double max = std::numeric_limits<double>::max();
  EXPECT_EQ(FormatFixedPrintf(-max, 60), Printf("%.*f", 60, -max));
  EXPECT_EQ(FormatFixed(max, 0), Printf("%.*f", 0, max));
}

TEST(FormatSignificantTest, IsPrintfG) {
  EXPECT_EQ(FormatSignificant(0.1, 6), "0.1");
  EXPECT_EQ(FormatSignificant(1234567.0, 6), "1.23457e+06");
  EXPECT_EQ(FormatSignificant(1e-5, 6), "1e-05");
  EXPECT_EQ(FormatSignificant(0.0001, 6), "0.0001");
  EXPECT_EQ(FormatSignificant(100000.0, 6), "100000");
  EXPECT_EQ(FormatSignificant(1000000.0, 6), "1e+06");
  for (double v : Samples()) {
    for (int p : {1, 3, 6, 9, 12, 17, 20}) ASSERT_EQ(FormatSignificant(v, p), Printf("%.*g", p, v));
  }
}

TEST(FormatScientificTest, IsPrintfE) {
  EXPECT_EQ(FormatScientific(1234.5, 3), "1.234e+03");  // 1234.5 is exact: tie to even
  EXPECT_EQ(FormatScientific(-0.000123, 6), "-1.230000e-04");
  EXPECT_EQ(FormatScientific(0.0, 2), "0.00e+00");
  EXPECT_EQ(FormatScientific(1e300, 1), "1.0e+300");
  for (double v : Samples()) {
    for (int n : {0, 2, 6, 16}) ASSERT_EQ(FormatScientific(v, n), Printf("%.*e", n, v));
  }
}

TEST(FormatJsonNumberTest, IsWhatTheJsonFilesHold) {
  EXPECT_EQ(FormatJsonNumber(1.0), "1.0");
  EXPECT_EQ(FormatJsonNumber(0.1), "0.1");
  EXPECT_EQ(FormatJsonNumber(1e-5), "1e-05");
  EXPECT_EQ(FormatJsonNumber(-2.5), "-2.5");
  for (double v : Samples()) ASSERT_EQ(Bits(ReadBack(FormatJsonNumber(v))), Bits(v));
}

TEST(NonFiniteTest, EachFunctionStatesWhatItPrints) {
  const double minus_nan = -kNaN;
  ASSERT_TRUE(std::signbit(minus_nan));
  for (double v : {kNaN, minus_nan, kInf, -kInf}) {
    // printf's texts, sign of a NaN included.
    EXPECT_EQ(FormatShortest(v), Printf("%.*g", 6, v));
    EXPECT_EQ(FormatFixedPrintf(v, 3), Printf("%.*f", 3, v));
    EXPECT_EQ(FormatSignificant(v, 6), Printf("%.*g", 6, v));
    EXPECT_EQ(FormatScientific(v, 6), Printf("%.*e", 6, v));
    EXPECT_EQ(FormatMaxDigits(v), Printf("%.*g", 17, v));
    EXPECT_EQ(FormatMaxDigits(static_cast<float>(v)), Printf("%.*g", 9, v));
  }
  EXPECT_EQ(FormatShortest(kNaN), "nan");
  EXPECT_EQ(FormatShortest(minus_nan), "-nan");
  EXPECT_EQ(FormatShortest(kInf), "inf");
  EXPECT_EQ(FormatShortest(-kInf), "-inf");
  EXPECT_EQ(FormatFixedPrintf(minus_nan, 2), "-nan");
  EXPECT_EQ(FormatMaxDigits(-kInf), "-inf");
  // FormatFixed and FormatJsonNumber: no sign on any NaN.
  for (const auto& format : {+[](double v) { return FormatFixed(v, 4); },
                             +[](double v) { return FormatJsonNumber(v); }}) {
    EXPECT_EQ(format(kNaN), "nan");
    EXPECT_EQ(format(minus_nan), "nan");
    EXPECT_EQ(format(kInf), "inf");
    EXPECT_EQ(format(-kInf), "-inf");
  }
}

TEST(PrecisionTest, OutOfRangeIsAnError) {
  EXPECT_THROW(FormatFixed(1.0, -1), Error);
  EXPECT_THROW(FormatFixed(1.0, 61), Error);
  EXPECT_THROW(FormatFixedPrintf(1.0, -1), Error);
  EXPECT_THROW(FormatSignificant(1.0, 0), Error);
  EXPECT_THROW(FormatScientific(1.0, -1), Error);
  EXPECT_EQ(FormatFixed(1.0, 60), "1." + std::string(60, '0'));
}

TEST(PadLeftTest, IsThePrintfWidth) {
  EXPECT_EQ(PadLeft("1.5", 6), "   1.5");
  EXPECT_EQ(PadLeft("123456", 3), "123456");
  EXPECT_EQ(PadLeft(FormatScientific(-1.5, 6), 13), Printf("%13.*e", 6, -1.5));
  EXPECT_EQ(PadLeft(FormatFixedPrintf(3.14159, 3), 8), Printf("%8.*f", 3, 3.14159));
}

TEST(QuotedTest, DoubleAndSingleQuotes) {
  EXPECT_EQ(Quoted("h1_cm"), "\"h1_cm\"");
  EXPECT_EQ(Quoted(""), "\"\"");
  EXPECT_EQ(SingleQuoted("h1_cm"), "'h1_cm'");
  EXPECT_EQ(Quoted("a\"b"), "\"a\"b\"");  // not escaped
}

// Every function, on numbers whose text would show a decimal separator or digit grouping.
std::vector<std::string> AllForms() {
  return {FormatShortest(1234567.25),   FormatFixed(1234567.25, 2),  FormatFixedPrintf(-1234.5, 1),
          FormatSignificant(1234.5, 6), FormatScientific(1234.5, 2), FormatMaxDigits(1234.5),
          FormatMaxDigits(1234.5f),     FormatJsonNumber(1234567.25)};
}

const std::vector<std::string> kCLocaleForms = {
    "1234567.25", "1234567.25", "-1234.5", "1234.5", "1.23e+03", "1234.5", "1234.5", "1234567.25"};

// A decimal comma and groups of three digits separated by '.', as in German.
struct CommaPunct : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};

TEST(LocaleTest, TheCLocaleFormsAreTheContract) { EXPECT_EQ(AllForms(), kCLocaleForms); }

TEST(LocaleTest, AGlobalCppLocaleWithADecimalCommaAndGroupingChangesNothing) {
  const std::locale comma(std::locale::classic(), new CommaPunct);
  const std::locale previous = std::locale::global(comma);
  // The locale is in force: a stream made now prints the comma and the groups.
  std::ostringstream stream;
  stream << 1234.5;
  const std::string streamed = stream.str();
  const std::vector<std::string> forms = AllForms();
  std::locale::global(previous);
  EXPECT_EQ(streamed, "1.234,5");
  EXPECT_EQ(forms, kCLocaleForms);
}

TEST(LocaleTest, CheckMessagesPrintNumbersAsTheCLocaleDoes) {
  const std::locale comma(std::locale::classic(), new CommaPunct);
  const std::locale previous = std::locale::global(comma);
  std::string message;
  try {
    ANFIS_CHECK(false) << "value " << 1234.5;
  } catch (const Error& e) {
    message = e.what();
  }
  std::locale::global(previous);
  EXPECT_NE(message.find("value 1234.5"), std::string::npos) << message;
}

TEST(LocaleTest, ACLocaleWithADecimalCommaChangesNothingWhereOneIsInstalled) {
  // Not every machine has such a locale; where none is installed, the test above (which always
  // runs) is what can be tested, and this one checks that the C locale is in force.
  const std::string previous = std::setlocale(LC_ALL, nullptr);
  const char* installed = nullptr;
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "de_DE",
                           "fr_FR", "nl_NL.UTF-8", "it_IT.UTF-8", "es_ES.UTF-8", "ru_RU.UTF-8"}) {
    if (std::setlocale(LC_ALL, name) != nullptr && std::localeconv()->decimal_point[0] == ',') {
      installed = name;
      break;
    }
  }
  const std::string printed = Printf("%.*f", 1, 0.5);
  const std::vector<std::string> forms = AllForms();
  std::setlocale(LC_ALL, previous.c_str());
  EXPECT_EQ(printed, installed != nullptr ? "0,5" : "0.5") << (installed ? installed : "C");
  EXPECT_EQ(forms, kCLocaleForms);
}

}  // namespace
}  // namespace anfis
