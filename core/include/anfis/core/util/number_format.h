// The one number formatter of host code: every message, table, log, picture script, exchange
// file and generated source prints its numbers through these functions, so that one number reads
// the same everywhere and no writer depends on the locale.
//
// Contract (v is a double; "printf" means glibc's printf in the "C" locale):
//   FormatShortest(v)        the shortest text that reads back to exactly v, as std::to_chars(v)
//                            without a precision: 0.1 -> "0.1", 100 -> "100", 1e21 -> "1e+21",
//                            1e-5 -> "1e-05", 5e-324 -> "5e-324", -0.0 -> "-0".
//   FormatFixed(v, n)        n digits after the point (0 <= n <= 60), rounded to nearest from the
//                            exact binary value (ties to even) like printf "%.*f":
//                            (2.5, 0) -> "2", (0.125, 2) -> "0.12", (2.675, 2) -> "2.67" (2.675 is
//                            2.67499... in binary), (1234.5, 1) -> "1234.5". A result that reads
//                            as zero has no sign: (-1e-9, 4) -> "0.0000", (-0.0, 1) -> "0.0".
//   FormatFixedPrintf(v, n)  exactly printf "%.*f", sign of zero kept: (-1e-9, 4) -> "-0.0000".
//   FormatSignificant(v, p)  exactly printf "%.*g" (1 <= p <= 40): p significant digits, trailing
//                            zeros dropped, exponent form when the exponent is < -4 or >= p:
//                            (0.1, 6) -> "0.1", (1234567, 6) -> "1.23457e+06", (1e-5, 6) ->
//                            "1e-05". p = 6 is "%g" and what a default std::ostream prints.
//   FormatScientific(v, n)   exactly printf "%.*e": (1234.5, 3) -> "1.234e+03" (2 <= exponent
//                            digits).
//   FormatMaxDigits(v)       std::numeric_limits<double>::max_digits10 = 17 significant digits,
//                            printf "%.17g", the form the code generator and the exchange formats
//                            print: 0.1 -> "0.10000000000000001", 1 -> "1". It always reads back
//                            to v; it is longer than FormatShortest where that suffices.
//   FormatMaxDigits(f)       the float f with max_digits10 = 9 digits, printf "%.9g" of the
//                            float's exact value: 0.1f -> "0.100000001".
//   FormatJsonNumber(v)      the number as nlohmann::json dumps it in our JSON files (shortest
//                            round trip; an integral value keeps ".0"; exponent form only beyond
//                            1e15 or below 1e-4): 1 -> "1.0", 0.1 -> "0.1", 1e-5 -> "1e-05".
//   PadLeft(s, w)            s preceded by blanks to at least w characters, the width of a
//                            printf conversion ("%8.3f" is PadLeft(FormatFixedPrintf(v, 3), 8)).
//
// Non-finite values never throw: FormatShortest, FormatFixedPrintf, FormatSignificant,
// FormatScientific and FormatMaxDigits print "inf", "-inf", "nan" and "-nan" (a NaN with its sign
// bit set), as printf does; FormatFixed and FormatJsonNumber print "inf", "-inf" and "nan" (no
// sign on any NaN). A precision outside the stated range is a programming error (ANFIS_CHECK).
//
// Locale independence: all of them are built on std::to_chars, which the standard defines "as if
// by printf in the C locale" whatever std::locale::global or setlocale say; so a user's locale with
// a decimal comma or digit grouping cannot turn "0.5" into "0,5" or "1000" into "1.000" in a file
// another program (or our own reader, which uses std::from_chars) reads back.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace anfis {

std::string FormatShortest(double v);
std::string FormatFixed(double v, int decimals);
std::string FormatFixedPrintf(double v, int decimals);
std::string FormatSignificant(double v, int digits);
std::string FormatScientific(double v, int decimals);
std::string FormatMaxDigits(double v);
std::string FormatMaxDigits(float v);
std::string FormatJsonNumber(double v);
std::string PadLeft(std::string s, std::size_t width);

// Names in messages: Quoted("h1_cm") -> "\"h1_cm\"", SingleQuoted("h1_cm") -> "'h1_cm'". The text
// is not escaped (a quote inside stays as it is).
inline std::string Quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }
inline std::string SingleQuoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace anfis
