// The cells the campaign report's Markdown (campaign_report.cc) and HTML (campaign_html.cc)
// share, so that both say the same figure the same way.
#pragma once

#include <cmath>
#include <string>

#include "anfis/core/util/number_format.h"
#include "anfis/validation/campaign_report.h"

namespace anfis::validation::cells {

// A fraction as a percentage with one decimal, without the sign: 0.913 -> "91.3".
inline std::string Pct(double x) { return FormatFixedPrintf(100 * x, 1); }

// "91.3 % [87.6, 94.0]": k of n with its interval; "-" when n = 0.
inline std::string Rate(int k, int n, const Interval& ci) {
  if (n == 0) return "-";
  return Pct(static_cast<double>(k) / n) + " % [" + Pct(ci.lo) + ", " + Pct(ci.hi) + "]";
}

inline std::string Seconds(double x) { return std::isnan(x) ? "-" : FormatShortest(x); }

// "median / p90 / p99 / max" in s; "-" for an empty sample.
inline std::string Delays(const Distribution& d) {
  if (d.n == 0) return "-";
  return Seconds(d.median) + " / " + Seconds(d.p90) + " / " + Seconds(d.p99) + " / " +
         Seconds(d.max);
}

// The header of operating-point band b: "12.0-16.0 cm".
inline std::string BandHeader(const CampaignFigures& f, int b) {
  return FormatFixedPrintf(f.band_edges_cm[b], 1) + "-" +
         FormatFixedPrintf(f.band_edges_cm[b + 1], 1) + " cm";
}

// "69 / 75 (92.0 %)" for class k in band b; "-" without runs.
inline std::string BandCell(const CampaignFigures& f, std::size_t k, std::size_t b) {
  const int n = f.band_runs[k][b], i = f.band_identified[k][b];
  if (n == 0) return "-";
  return std::to_string(i) + " / " + std::to_string(n) + " (" + Pct(static_cast<double>(i) / n) +
         " %)";
}

}  // namespace anfis::validation::cells
