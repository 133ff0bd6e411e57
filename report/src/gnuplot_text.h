// Text helpers shared by the gnuplot script generators (plot.cc, summary_plots.cc), internal to
// report/: quoting for gnuplot strings, the line colours and the settings every picture starts
// with. One copy, so that all pictures of a report look alike.
#pragma once

#include <cstddef>
#include <string>

namespace anfis::report_internal {

// Line colours of successive curves: distinct on screen and in grey-scale print.
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                    "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
constexpr std::size_t kNumColours = sizeof(kColours) / sizeof(kColours[0]);
// Height of the band above the panels that holds the overall title, in pixels.
constexpr int kTitleBandPx = 40;

// A gnuplot single-quoted string: no escapes are interpreted inside, '' is one quote. Control
// characters would end the command, so they become blanks.
inline std::string Quote(const std::string& text) {
  std::string out = "'";
  for (const char ch : text) {
    if (ch == '\'') {
      out += "''";
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      out += ' ';
    } else {
      out += ch;
    }
  }
  return out + "'";
}

// Settings shared by every picture: text taken literally, a white page, a light grid, the line
// colours as linetypes 1 ... kNumColours (cycling), curves that survive scaling.
inline std::string StylePreamble() {
  std::string s;
  s += "set encoding utf8\n";
  s += "set termoption noenhanced\n";
  s += "set style line 100 lc rgb '#d9d9d9' lw 1 dt 1\n";
  s += "set grid xtics ytics ls 100\n";
  s += "set border 3 lw 1\n";
  s += "set tics nomirror out scale 0.6\n";
  s += "set linetype cycle " + std::to_string(kNumColours) + "\n";
  for (std::size_t k = 0; k < kNumColours; ++k) {
    s += "set linetype " + std::to_string(k + 1) + " lc rgb '" + kColours[k] + "' lw 2 dt 1\n";
  }
  return s;
}

}  // namespace anfis::report_internal
