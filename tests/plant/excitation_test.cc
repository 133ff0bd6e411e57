// The open-loop excitation generator (plant/include/anfis/plant/excitation.h): determinism,
// coverage of the regions the observers need, the guard's inflow budget, hold times, and logs
// that pass the strict reader with a matching sidecar.
#include "anfis/plant/excitation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/log/log_sidecar.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"

namespace anfis::plant {
namespace {

PlantParameters Default() { return LoadPlantParameters(kDefaultPlantFile); }

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(ANFIS_BINARY_DIR) / "test_tmp" / "excitation";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

LogWriteOptions FourDecimals() {
  LogWriteOptions o;
  o.decimals = 4;
  return o;
}

// Orifice flow beta a sqrt(2 g dh), written out here rather than taken from the model.
double Orifice(double beta, double area, double g, double dh) {
  return dh > 0 ? beta * area * std::sqrt(2 * g * dh) : 0.0;
}

// The three default-length logs the coverage tests look at (seeds 1-3, 4 h each), made once.
struct ExcitationRun {
  ExcitationOptions options;
  ExcitationSummary summary;
  Log log;
};
const std::vector<ExcitationRun>& DefaultRuns() {
  static const std::vector<ExcitationRun> runs = [] {
    std::vector<ExcitationRun> out;
    for (std::uint64_t seed : {1, 2, 3}) {
      ExcitationRun r;
      r.options.seed = seed;
      r.log = GenerateExcitationLog(Default(), r.options, &r.summary);
      out.push_back(std::move(r));
    }
    return out;
  }();
  return runs;
}

TEST(ExcitationOptions, DefaultsAreValidAndBadFieldsAreNamed) {
  std::string error;
  EXPECT_TRUE(ExcitationOptions{}.IsValid(&error)) << error;
  auto expect_invalid = [](ExcitationOptions o, const std::string& word) {
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << word;
    EXPECT_NE(why.find(word), std::string::npos) << why;
  };
  ExcitationOptions o;
  o.hold_min_s = 2000;
  expect_invalid(o, "hold");
  o = {};
  o.u1_zero_probability = 0.6;
  o.u1_full_probability = 0.6;
  expect_invalid(o, "u1 probabilities");
  o = {};
  o.u2_low_probability = 0.9;
  expect_invalid(o, "u2");
  o = {};
  o.u_resolution_pct = 0.3;  // 100 / 0.3 is not a whole number of steps
  expect_invalid(o, "u_resolution_pct");
  o = {};
  o.guard_inflow_fraction = 1.0;
  expect_invalid(o, "guard_inflow_fraction");
  o = {};
  o.duration_s = 0.5;
  expect_invalid(o, "duration_s");
  o = {};
  o.sample_time_s = std::nan("");
  expect_invalid(o, "sample_time_s");
  o = {};
  o.low_watermark_cm = 56;
  expect_invalid(o, "low_watermark_cm");
  o = {};
  o.noise_std_cm = -1;
  expect_invalid(o, "noise_std_cm");
}

TEST(ExcitationOptions, JsonRoundTripAndValidation) {
  ExcitationOptions o;
  o.seed = 18446744073709551615ULL;
  o.duration_s = 1234.5;
  o.initial_levels_cm = {1, 2, 3};
  o.quantize = false;
  const std::string text = DumpJson(ExcitationOptionsToJson(o));
  const ExcitationOptions back = ParseExcitationOptions(JsonCursor::Parse(text, "o.json"));
  EXPECT_EQ(back.seed, o.seed);
  EXPECT_EQ(back.duration_s, 1234.5);
  EXPECT_EQ(back.initial_levels_cm, o.initial_levels_cm);
  EXPECT_FALSE(back.quantize);
  EXPECT_EQ(DumpJson(ExcitationOptionsToJson(back)), text);
  // Absent members keep their defaults.
  EXPECT_EQ(ParseExcitationOptions(JsonCursor::Parse("{}", "o.json")).hold_max_s, 1000.0);
  try {
    ParseExcitationOptions(JsonCursor::Parse(R"({"hold_mx_s": 5})", "o.json"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "o.json: /hold_mx_s");
  }
  try {
    ParseExcitationOptions(JsonCursor::Parse(R"({"guard_inflow_fraction": 1.5})", "o.json"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.what_only().find("guard_inflow_fraction"), std::string::npos) << e.what();
  }
}

TEST(Excitation, SameSeedSameLogDifferentSeedDifferentLog) {
  ExcitationOptions o;
  o.duration_s = 3600;
  o.seed = 11;
  const std::string a = FormatLogCsv(GenerateExcitationLog(Default(), o), FourDecimals());
  const std::string b = FormatLogCsv(GenerateExcitationLog(Default(), o), FourDecimals());
  EXPECT_EQ(a, b);
  // Bit-identical, not only at 4 decimals.
  EXPECT_EQ(FormatLogCsv(GenerateExcitationLog(Default(), o)),
            FormatLogCsv(GenerateExcitationLog(Default(), o)));
  o.seed = 12;
  const std::string c = FormatLogCsv(GenerateExcitationLog(Default(), o), FourDecimals());
  EXPECT_NE(a, c);
  EXPECT_EQ(a.size() > 0, c.size() > 0);
}

TEST(Excitation, LogHasTheRigColumnsAndPassesTheStrictReader) {
  ExcitationOptions o;
  o.duration_s = 1800;
  o.sample_time_s = 0.5;
  const Log log = GenerateExcitationLog(Default(), o);
  const Log read = ParseLogCsv(FormatLogCsv(log, FourDecimals()), "excite.csv");
  EXPECT_EQ(read.columns,
            (std::vector<std::string>{"t_s", "u1_pct", "u2_pct", "h1_cm", "h2_cm", "h3_cm",
                                      "h1_true_cm", "h2_true_cm", "h3_true_cm"}));
  EXPECT_EQ(read.rows(), 3601u);  // t = 0, 0.5, ..., 1800
  EXPECT_EQ(read.Column("t_s").back(), 1800.0);
  EXPECT_EQ(read.SampleTime(), 0.5);
  // The written u values (0.1 % grid) read back exactly at 4 decimals.
  EXPECT_EQ(read.Column("u1_pct"), log.Column("u1_pct"));
  EXPECT_EQ(read.Column("u2_pct"), log.Column("u2_pct"));
}

TEST(Excitation, SidecarDescribesTheLogAndRegeneratesIt) {
  ExcitationOptions o;
  o.duration_s = 900;
  o.seed = 5;
  const PlantParameters p = Default();
  const Log log = GenerateExcitationLog(p, o);
  const std::string csv = TempPath("excite_5.csv");
  WriteLogWithSidecar(csv, log, MakeExcitationSidecar(p, o, log), FourDecimals());
  const LogWithSidecar pair = ReadLogWithSidecar(csv);
  EXPECT_EQ(pair.sidecar.source, "simulator");
  ASSERT_TRUE(pair.sidecar.seed.has_value());
  EXPECT_EQ(*pair.sidecar.seed, 5u);
  EXPECT_EQ(pair.sidecar.units.at("h2_true_cm"), "cm");
  EXPECT_EQ(pair.sidecar.units.at("u1_pct"), "%");
  EXPECT_EQ(pair.sidecar.sample_time_s, 1.0);
  // The sidecar alone is enough to make the same log again.
  const JsonCursor sidecar = JsonCursor::ParseFile(SidecarPath(csv));
  const PlantParameters p2 = ParsePlantParameters(sidecar["plant_parameters"]);
  const ExcitationOptions o2 = ParseExcitationOptions(sidecar["generator"]);
  EXPECT_EQ(FormatLogCsv(GenerateExcitationLog(p2, o2), FourDecimals()),
            FormatLogCsv(log, FourDecimals()));
}

TEST(Excitation, CoversZeroAndFullU1AndTheWholeLevelRange) {
  const double watermark = ExcitationOptions{}.high_watermark_cm;
  std::array<std::array<double, 5>, 3> band_rows{};
  double total_rows = 0;
  for (const ExcitationRun& run : DefaultRuns()) {
    SCOPED_TRACE("seed " + std::to_string(run.options.seed));
    const Log& log = run.log;
    ASSERT_EQ(log.rows(), 14401u);  // 4 h at 1 s, both ends included
    const double n = static_cast<double>(log.rows());
    // u1 at exactly 0 % and 100 %, each at least 10 % of the time (probabilities 0.2 and 0.25
    // per hold; the guard ends 100 % holds early, so that share is lower).
    const std::vector<double>& u1 = log.Column("u1_pct");
    const double zero = static_cast<double>(std::count(u1.begin(), u1.end(), 0.0)) / n;
    const double full = static_cast<double>(std::count(u1.begin(), u1.end(), 100.0)) / n;
    EXPECT_GE(zero, 0.10);
    EXPECT_GE(full, 0.10);
    EXPECT_EQ(zero, run.summary.u1_zero_fraction);
    EXPECT_EQ(full, run.summary.u1_full_fraction);
    // u2 at 0 %, in the low range, and high.
    const std::vector<double>& u2 = log.Column("u2_pct");
    const auto u2_share = [&](double lo, double hi) {
      return static_cast<double>(std::count_if(u2.begin(), u2.end(),
                                               [&](double v) { return v >= lo && v <= hi; })) /
             n;
    };
    EXPECT_GE(u2_share(0, 0), 0.10);
    EXPECT_GE(u2_share(1e-9, 15), 0.10);
    EXPECT_GE(u2_share(50, 100), 0.05);
    // Every value inside 0-100 %.
    EXPECT_EQ(u2_share(0, 100), 1.0);
    // Levels: true levels inside the tanks, never above the watermark by more than 2 cm, no
    // spill; each tank reaches 45 cm and, after the initial fill from empty, comes back below
    // 25 cm (the lower half of the tank) within the log.
    EXPECT_EQ(run.summary.spill_cm3, 0.0);
    for (int i = 0; i < 3; ++i) {
      const std::vector<double>& h = log.Column("h" + std::to_string(i + 1) + "_true_cm");
      const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
      EXPECT_GE(*lo, 0.0);
      EXPECT_LE(*hi, 60.0);
      EXPECT_LE(*hi, watermark + 2.0);
      EXPECT_GE(*hi, 45.0);
      EXPECT_LT(*std::min_element(h.begin() + 3600, h.end()), 25.0);
      EXPECT_EQ(*lo, run.summary.level_min_cm[i]);
      EXPECT_EQ(*hi, run.summary.level_max_cm[i]);
      for (double v : h) {
        if (v < 50.0) band_rows[i][static_cast<size_t>(v / 10.0)] += 1;
      }
    }
    total_rows += n;
  }
  // Over the three logs every 10 cm band below 50 cm holds at least 3 % of the samples.
  for (int i = 0; i < 3; ++i) {
    for (int b = 0; b < 5; ++b) {
      EXPECT_GE(band_rows[i][b] / total_rows, 0.03) << "h" << i + 1 << " band " << 10 * b;
    }
  }
}

TEST(Excitation, HoldTimesAreLogUniformWithinTheirBounds) {
  std::vector<double> holds;
  for (const ExcitationRun& run : DefaultRuns()) {
    holds.insert(holds.end(), run.summary.hold_times_s.begin(), run.summary.hold_times_s.end());
  }
  ASSERT_GT(holds.size(), 300u);
  double sum_log10 = 0;
  size_t below_100 = 0;
  for (double t : holds) {
    EXPECT_GE(t, 10.0);  // whole samples of 1 s within [10, 1000] s
    EXPECT_LE(t, 1000.0);
    EXPECT_EQ(t, std::round(t));
    sum_log10 += std::log10(t);
    below_100 += t < 100.0;
  }
  // log10(hold) is uniform on [1, 3]: mean 2, standard deviation 2 / sqrt(12); half the holds
  // are below the geometric mean 100 s. Bounds at 4 standard errors.
  const double n = static_cast<double>(holds.size());
  EXPECT_NEAR(sum_log10 / n, 2.0, 4 * (2 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(static_cast<double>(below_100) / n, 0.5, 4 * 0.5 / std::sqrt(n));
}

TEST(Excitation, EveryStepOfU1FollowsAFullHoldOrAGuard) {
  // Read off the log: a run of constant u1 lasts at least hold_min_s unless a guard ended it
  // (or it is the last run, cut by the end of the log).
  for (const ExcitationRun& run : DefaultRuns()) {
    const std::vector<double>& t = run.log.Column("t_s");
    const std::vector<double>& u1 = run.log.Column("u1_pct");
    const std::vector<double>& guards = run.summary.guard_times_s;
    size_t start = 0, steps = 0, guarded = 0;
    for (size_t k = 1; k < u1.size(); ++k) {
      if (u1[k] == u1[k - 1]) continue;
      ++steps;
      if (std::find(guards.begin(), guards.end(), t[k]) != guards.end()) {
        ++guarded;
      } else {
        EXPECT_GE(t[k] - t[start], run.options.hold_min_s) << "step at t = " << t[k];
      }
      start = k;
    }
    EXPECT_GT(steps, 40u);
    EXPECT_LT(guarded, steps / 2);
    EXPECT_EQ(static_cast<int>(guards.size()),
              run.summary.high_guard_activations + run.summary.low_guard_activations);
  }
}

TEST(ExcitationSignal, HighGuardKeepsTheInflowBudget) {
  const PlantParameters p = Default();
  const ExcitationOptions defaults;
  const double g = p.gravity_cm_s2;
  const double f = defaults.guard_inflow_fraction;
  // Tank 1 above the watermark: the budget is k1 u1 + k2 u2 <= f q3 and k1 u1 <= f q12.
  const Levels y{56.0, 50.0, 45.0};
  const double q3 = Orifice(p.beta3, p.a3_cm2, g, y[2]);
  const double q12 = Orifice(p.beta12, p.a12_cm2, g, y[0] - y[1]);
  int zero_u1 = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    ExcitationOptions o;
    o.seed = seed;
    ExcitationSignal signal(p, o);
    signal.Next({20, 15, 10});  // a normal first hold
    const auto [u1, u2] = signal.Next(y);
    EXPECT_LE(p.k1_cm3_per_pct_s * u1 + p.k2_cm3_per_pct_s * u2, f * q3 + 1e-9) << seed;
    EXPECT_LE(p.k1_cm3_per_pct_s * u1, f * q12 + 1e-9) << seed;
    EXPECT_EQ(signal.high_guard_activations(), 1);
    ASSERT_EQ(signal.guard_times_s().size(), 1u);
    EXPECT_EQ(signal.guard_times_s()[0], 1.0);  // the second call is t = 1 s
    zero_u1 += u1 == 0.0;
    // Still above but not higher by guard_retrigger_cm: no new guard; higher: a new one.
    signal.Next({56.2, 50, 45});
    EXPECT_EQ(signal.high_guard_activations(), 1);
    signal.Next({56.6, 50, 45});
    EXPECT_EQ(signal.high_guard_activations(), 2);
  }
  // Drawn from the same distribution under the budget, not forced to 0: most draws are interior.
  EXPECT_LT(zero_u1, 200);
}

TEST(ExcitationSignal, HighGuardOnEveryTankLimitsBothInputs) {
  const PlantParameters p = Default();
  const double g = p.gravity_cm_s2;
  const double f = ExcitationOptions{}.guard_inflow_fraction;
  // All three tanks above the watermark, flowing 1 -> 2 -> 3 -> out.
  const Levels y{56.0, 55.8, 55.5};
  const double q12 = Orifice(p.beta12, p.a12_cm2, g, y[0] - y[1]);
  const double q23 = Orifice(p.beta23, p.a23_cm2, g, y[1] - y[2]);
  const double q3 = Orifice(p.beta3, p.a3_cm2, g, y[2]);
  ASSERT_GT(q3, q23);
  int interior = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    ExcitationOptions o;
    o.seed = seed;
    ExcitationSignal signal(p, o);
    const auto [u1, u2] = signal.Next(y);
    const double in1 = p.k1_cm3_per_pct_s * u1, in3 = p.k2_cm3_per_pct_s * u2;
    EXPECT_LE(in1 + in3, f * q3 + 1e-9) << seed;    // the stored volume falls
    EXPECT_LE(in1, f * q12 + 1e-9) << seed;         // tank 1 falls
    EXPECT_LE(in1, f * q23 + 1e-9) << seed;         // tank 2's supply dries up
    EXPECT_LE(in3, f * (q3 - q23) + 1e-9) << seed;  // tank 3 falls
    interior += u1 > 0 || u2 > 0;
  }
  EXPECT_GT(interior, 50);
}

TEST(ExcitationSignal, LowGuardRefillsEmptyTanks) {
  const PlantParameters p = Default();
  const ExcitationOptions defaults;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    ExcitationOptions o;
    o.seed = seed;
    ExcitationSignal signal(p, o);
    signal.Next({30, 25, 20});
    const auto [u1, u2] = signal.Next({0.5, 0.2, 0.0});
    EXPECT_GE(p.k1_cm3_per_pct_s * u1 + p.k2_cm3_per_pct_s * u2,
              defaults.low_guard_min_inflow_cm3_s)
        << seed;
    EXPECT_EQ(signal.low_guard_activations(), 1);
    signal.Next({0.6, 0.3, 0.1});  // still empty: the same guard, no new activation
    EXPECT_EQ(signal.low_guard_activations(), 1);
  }
}

TEST(ExcitationSignal, ValuesHoldBetweenSteps) {
  ExcitationOptions o;
  o.hold_min_s = 30;
  o.hold_max_s = 30;  // every hold exactly 30 samples
  ExcitationSignal signal(Default(), o);
  std::vector<std::pair<double, double>> u;
  for (int k = 0; k < 300; ++k) u.push_back(signal.Next({20, 15, 10}));
  for (int k = 0; k < 300; ++k) {
    if (k % 30 != 0) {
      EXPECT_EQ(u[k], u[k - 1]) << k;
    }
  }
  int changes = 0;
  for (int k = 30; k < 300; k += 30) changes += u[k] != u[k - 1];
  EXPECT_GE(changes, 5);
  for (double t : signal.hold_times_s()) EXPECT_EQ(t, 30.0);
  EXPECT_EQ(signal.hold_times_s().size(), 20u);  // 10 holds of each input
}

TEST(Excitation, MeasuredLevelsCarryTheConfiguredSensorModel) {
  const PlantParameters p = Default();
  ExcitationOptions o;
  o.duration_s = 7200;
  const Log log = GenerateExcitationLog(p, o);
  const double step = p.tank_height_cm / (std::pow(2.0, o.adc_bits) - 1);  // ADC step, cm
  double sum = 0, sum_sq = 0, count = 0;
  for (int i = 1; i <= 3; ++i) {
    const std::vector<double>& y = log.Column("h" + std::to_string(i) + "_cm");
    const std::vector<double>& h = log.Column("h" + std::to_string(i) + "_true_cm");
    for (size_t k = 0; k < y.size(); ++k) {
      EXPECT_NEAR(y[k] / step, std::round(y[k] / step), 1e-6);
      if (h[k] > 1.0 && h[k] < 59.0) {  // away from the clamps of the 4-20 mA span
        const double e = y[k] - h[k];
        sum += e;
        sum_sq += e * e;
        count += 1;
      }
    }
  }
  // Quantisation adds a uniform error of variance step^2 / 12 to the noise's 0.05^2.
  const double mean = sum / count;
  const double sd = std::sqrt(sum_sq / count - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(sd, std::sqrt(0.05 * 0.05 + step * step / 12), 0.003);

  // Without noise and quantisation the measured levels are the true ones.
  o.noise_std_cm = 0;
  o.quantize = false;
  o.duration_s = 600;
  const Log exact = GenerateExcitationLog(p, o);
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(exact.Column("h" + std::to_string(i) + "_cm"),
              exact.Column("h" + std::to_string(i) + "_true_cm"));
  }
}

TEST(Excitation, InvalidInputsAreErrors) {
  PlantParameters p = Default();
  ExcitationOptions o;
  o.high_watermark_cm = 60.0;  // at the tank top: the guard could not prevent a spill
  EXPECT_THROW(GenerateExcitationLog(p, o), Error);
  o = {};
  o.initial_levels_cm = {70, 0, 0};
  EXPECT_THROW(GenerateExcitationLog(p, o), Error);
  o = {};
  o.hold_max_s = -1;
  EXPECT_THROW(GenerateExcitationLog(p, o), Error);
  p.k1_cm3_per_pct_s = 0;
  EXPECT_THROW(GenerateExcitationLog(p, ExcitationOptions{}), Error);
}

TEST(Excitation, BriefReportStatesTheCoverage) {
  const std::string report = DefaultRuns()[0].summary.BriefReport();
  EXPECT_NE(report.find("14401 samples over 4.00 h"), std::string::npos) << report;
  EXPECT_NE(report.find("u1 = 100 %"), std::string::npos) << report;
  EXPECT_NE(report.find("spill 0.000 cm^3"), std::string::npos) << report;
}

}  // namespace
}  // namespace anfis::plant
