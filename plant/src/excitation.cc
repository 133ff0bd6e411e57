#include "anfis/plant/excitation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/simulator.h"

namespace anfis::plant {

namespace {

// Random streams derived from the one seed, so that signal and noise never share numbers.
constexpr std::uint64_t kSignalStream = 0;
constexpr std::uint64_t kSensorStream = 1;
// Rejection sampling under a guard budget gives up after this many draws (then the drawn
// inputs go to the safe extreme); with the atoms at 0 % and 100 % it practically never does.
constexpr int kMaxBudgetAttempts = 200;

bool Finite(double v) { return std::isfinite(v); }

// Steps of u_resolution_pct across 0..100 %, or 0 for continuous values.
long long ResolutionSteps(double resolution_pct) {
  return resolution_pct > 0 ? std::llround(100.0 / resolution_pct) : 0;
}

std::string Percent(double fraction) { return FormatFixedPrintf(100.0 * fraction, 1) + " %"; }

}  // namespace

bool ExcitationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(Finite(sample_time_s) && sample_time_s > 0)) return fail("sample_time_s must be > 0");
  if (!(Finite(duration_s) && duration_s >= sample_time_s)) {
    return fail("duration_s must be >= sample_time_s");
  }
  if (duration_s / sample_time_s > 1e8) return fail("duration_s / sample_time_s exceeds 1e8 rows");
  if (substeps < 1 || substeps > 1000) return fail("substeps must be in 1..1000");
  if (!(Finite(hold_min_s) && hold_min_s > 0 && Finite(hold_max_s) && hold_max_s >= hold_min_s)) {
    return fail("hold times must satisfy 0 < hold_min_s <= hold_max_s");
  }
  auto probability = [](double p) { return Finite(p) && p >= 0 && p <= 1; };
  if (!probability(u1_zero_probability) || !probability(u1_full_probability) ||
      u1_zero_probability + u1_full_probability > 1) {
    return fail("u1 probabilities must be in [0, 1] with a sum <= 1");
  }
  if (!probability(u2_zero_probability) || !probability(u2_full_probability) ||
      u2_zero_probability + u2_full_probability > 1) {
    return fail("u2 probabilities must be in [0, 1] with a sum <= 1");
  }
  if (!probability(u2_low_probability) ||
      u2_zero_probability + u2_full_probability + u2_low_probability > 1) {
    return fail("u2_low_probability must be in [0, 1] with all u2 probabilities summing to <= 1");
  }
  if (!(Finite(u2_low_max_pct) && u2_low_max_pct > 0 && u2_low_max_pct <= 100)) {
    return fail("u2_low_max_pct must be in (0, 100]");
  }
  if (!(Finite(u_resolution_pct) && u_resolution_pct >= 0 && u_resolution_pct <= 100)) {
    return fail("u_resolution_pct must be in [0, 100]");
  }
  if (u_resolution_pct > 0) {
    const double steps = 100.0 / u_resolution_pct;
    if (std::fabs(steps - std::round(steps)) > 1e-9 * steps) {
      return fail("u_resolution_pct must divide 100 % into whole steps");
    }
  }
  if (!(Finite(high_watermark_cm) && high_watermark_cm > 0)) {
    return fail("high_watermark_cm must be > 0");
  }
  if (!(Finite(guard_inflow_fraction) && guard_inflow_fraction > 0 && guard_inflow_fraction < 1)) {
    return fail("guard_inflow_fraction must be in (0, 1)");
  }
  if (!(Finite(guard_retrigger_cm) && guard_retrigger_cm > 0)) {
    return fail("guard_retrigger_cm must be > 0");
  }
  if (!(Finite(low_watermark_cm) && low_watermark_cm < high_watermark_cm)) {
    return fail("low_watermark_cm must be below high_watermark_cm (negative: off)");
  }
  if (!(Finite(low_guard_min_inflow_cm3_s) && low_guard_min_inflow_cm3_s >= 0)) {
    return fail("low_guard_min_inflow_cm3_s must be >= 0");
  }
  for (double h : initial_levels_cm) {
    if (!(Finite(h) && h >= 0)) return fail("initial_levels_cm must be >= 0");
  }
  if (!(Finite(noise_std_cm) && noise_std_cm >= 0)) return fail("noise_std_cm must be >= 0");
  if (adc_bits < 1 || adc_bits > 24) return fail("adc_bits must be in 1..24");
  return true;
}

nlohmann::ordered_json ExcitationOptionsToJson(const ExcitationOptions& o) {
  nlohmann::ordered_json j;
  j["duration_s"] = o.duration_s;
  j["sample_time_s"] = o.sample_time_s;
  j["substeps"] = o.substeps;
  j["hold_min_s"] = o.hold_min_s;
  j["hold_max_s"] = o.hold_max_s;
  j["u1_zero_probability"] = o.u1_zero_probability;
  j["u1_full_probability"] = o.u1_full_probability;
  j["u2_zero_probability"] = o.u2_zero_probability;
  j["u2_full_probability"] = o.u2_full_probability;
  j["u2_low_probability"] = o.u2_low_probability;
  j["u2_low_max_pct"] = o.u2_low_max_pct;
  j["u_resolution_pct"] = o.u_resolution_pct;
  j["high_watermark_cm"] = o.high_watermark_cm;
  j["guard_inflow_fraction"] = o.guard_inflow_fraction;
  j["guard_retrigger_cm"] = o.guard_retrigger_cm;
  j["low_watermark_cm"] = o.low_watermark_cm;
  j["low_guard_min_inflow_cm3_s"] = o.low_guard_min_inflow_cm3_s;
  j["initial_levels_cm"] = o.initial_levels_cm;
  j["noise_std_cm"] = o.noise_std_cm;
  j["quantize"] = o.quantize;
  j["adc_bits"] = o.adc_bits;
  j["seed"] = o.seed;
  return j;
}

ExcitationOptions ParseExcitationOptions(const JsonCursor& j) {
  j.RejectUnknownKeys({"duration_s",
                       "sample_time_s",
                       "substeps",
                       "hold_min_s",
                       "hold_max_s",
                       "u1_zero_probability",
                       "u1_full_probability",
                       "u2_zero_probability",
                       "u2_full_probability",
                       "u2_low_probability",
                       "u2_low_max_pct",
                       "u_resolution_pct",
                       "high_watermark_cm",
                       "guard_inflow_fraction",
                       "guard_retrigger_cm",
                       "low_watermark_cm",
                       "low_guard_min_inflow_cm3_s",
                       "initial_levels_cm",
                       "noise_std_cm",
                       "quantize",
                       "adc_bits",
                       "seed"});
  ExcitationOptions o;  // every member is optional; absent ones keep their defaults
  o.duration_s = j.NumberOr("duration_s", o.duration_s);
  o.sample_time_s = j.NumberOr("sample_time_s", o.sample_time_s);
  if (j.Has("substeps")) o.substeps = static_cast<int>(j["substeps"].IntegerInRange(1, 1000));
  o.hold_min_s = j.NumberOr("hold_min_s", o.hold_min_s);
  o.hold_max_s = j.NumberOr("hold_max_s", o.hold_max_s);
  o.u1_zero_probability = j.NumberOr("u1_zero_probability", o.u1_zero_probability);
  o.u1_full_probability = j.NumberOr("u1_full_probability", o.u1_full_probability);
  o.u2_zero_probability = j.NumberOr("u2_zero_probability", o.u2_zero_probability);
  o.u2_full_probability = j.NumberOr("u2_full_probability", o.u2_full_probability);
  o.u2_low_probability = j.NumberOr("u2_low_probability", o.u2_low_probability);
  o.u2_low_max_pct = j.NumberOr("u2_low_max_pct", o.u2_low_max_pct);
  o.u_resolution_pct = j.NumberOr("u_resolution_pct", o.u_resolution_pct);
  o.high_watermark_cm = j.NumberOr("high_watermark_cm", o.high_watermark_cm);
  o.guard_inflow_fraction = j.NumberOr("guard_inflow_fraction", o.guard_inflow_fraction);
  o.guard_retrigger_cm = j.NumberOr("guard_retrigger_cm", o.guard_retrigger_cm);
  o.low_watermark_cm = j.NumberOr("low_watermark_cm", o.low_watermark_cm);
  o.low_guard_min_inflow_cm3_s =
      j.NumberOr("low_guard_min_inflow_cm3_s", o.low_guard_min_inflow_cm3_s);
  if (j.Has("initial_levels_cm")) {
    const std::vector<double> h = j["initial_levels_cm"].NumberArray(3);
    o.initial_levels_cm = {h[0], h[1], h[2]};
  }
  o.noise_std_cm = j.NumberOr("noise_std_cm", o.noise_std_cm);
  o.quantize = j.BoolOr("quantize", o.quantize);
  if (j.Has("adc_bits")) o.adc_bits = static_cast<int>(j["adc_bits"].IntegerInRange(1, 24));
  if (j.Has("seed")) {
    const JsonCursor seed = j["seed"];
    // Parsed JSON keeps non-negative integers as unsigned 64-bit: every seed round-trips.
    if (!seed.raw().is_number_unsigned()) seed.Fail("expected a non-negative integer");
    o.seed = seed.raw().get<std::uint64_t>();
  }
  std::string error;
  if (!o.IsValid(&error)) j.Fail(error);
  return o;
}

std::string ExcitationSummary::BriefReport() const {
  std::string r = "excitation: " + std::to_string(samples) + " samples over " +
                  FormatFixedPrintf(duration_s / 3600.0, 2) + " h\n";
  r += "  u1 = 0 %: " + Percent(u1_zero_fraction) +
       " of the time, u1 = 100 %: " + Percent(u1_full_fraction) +
       "; u2 = 0 %: " + Percent(u2_zero_fraction) + ", u2 >= 50 %: " + Percent(u2_high_fraction) +
       "\n";
  for (int i = 0; i < 3; ++i) {
    r += "  h" + std::to_string(i + 1) + ": " + FormatFixedPrintf(level_min_cm[i], 2) + " .. " +
         FormatFixedPrintf(level_max_cm[i], 2) + " cm, per 10 cm band:";
    for (double f : level_band_fraction[i]) r += " " + Percent(f);
    r += "\n";
  }
  double hold_lo = 0, hold_hi = 0;
  if (!hold_times_s.empty()) {
    hold_lo = *std::min_element(hold_times_s.begin(), hold_times_s.end());
    hold_hi = *std::max_element(hold_times_s.begin(), hold_times_s.end());
  }
  r += "  holds: " + std::to_string(hold_times_s.size()) + " drawn, " +
       FormatFixedPrintf(hold_lo, 0) + " .. " + FormatFixedPrintf(hold_hi, 0) +
       " s; guards: " + std::to_string(high_guard_activations) + " high, " +
       std::to_string(low_guard_activations) + " low; spill " + FormatFixedPrintf(spill_cm3, 3) +
       " cm^3\n";
  return r;
}

ExcitationSignal::ExcitationSignal(const PlantParameters& params, const ExcitationOptions& options)
    : params_(params), options_(options), random_(Random::Derive(options.seed, kSignalStream)) {
  std::string error;
  if (!params_.IsValid(&error)) throw Error("excitation", "plant parameters: " + error);
  if (!options_.IsValid(&error)) throw Error("excitation", "options: " + error);
  if (!(options_.high_watermark_cm < params_.tank_height_cm)) {
    throw Error("excitation", "high_watermark_cm must be below the tank height");
  }
}

double ExcitationSignal::DrawValue(double zero_p, double full_p, double low_p, double low_max) {
  const double r = random_.Uniform();
  if (r < zero_p) return 0.0;
  if (r < zero_p + full_p) return 100.0;
  const double top = r < zero_p + full_p + low_p ? low_max : 100.0;
  const long long steps = ResolutionSteps(options_.u_resolution_pct);
  if (steps == 0) return random_.Uniform(0.0, top);
  // 100 k / n is the correctly rounded grid value, so that 0.1 % steps print as "12.3".
  const long long top_steps = std::max(
      1LL, static_cast<long long>(std::floor(top / 100.0 * static_cast<double>(steps) + 1e-9)));
  const std::int64_t k = random_.UniformInt(0, top_steps);
  return 100.0 * static_cast<double>(k) / static_cast<double>(steps);
}

long long ExcitationSignal::DrawHoldSamples() {
  // Log-uniform: every decade of hold time gets the same share of holds.
  const double hold =
      std::exp(random_.Uniform(std::log(options_.hold_min_s), std::log(options_.hold_max_s)));
  const long long n = std::max(1LL, std::llround(hold / options_.sample_time_s));
  hold_times_s_.push_back(static_cast<double>(n) * options_.sample_time_s);
  return n;
}

bool ExcitationSignal::WithinBudget(Budget b, const Levels& y, double u1, double u2) const {
  const double q1 = params_.k1_cm3_per_pct_s * u1;  // into tank 1
  const double q2 = params_.k2_cm3_per_pct_s * u2;  // into tank 3
  if (b == Budget::kLow) return q1 + q2 >= options_.low_guard_min_inflow_cm3_s;
  if (b == Budget::kNone) return true;
  const TankFlows f = ComputeFlows(params_, y, PlantInput{});
  const double fr = options_.guard_inflow_fraction;
  const double wm = options_.high_watermark_cm;
  if (q1 + q2 > fr * f.q3) return false;  // the stored volume must fall
  if (y[0] >= wm && q1 > fr * std::max(f.q12, 0.0)) return false;
  if (y[1] >= wm && q1 > fr * std::max(f.q23, 0.0)) return false;
  if (y[2] >= wm && q2 > fr * std::max(f.q3 - f.q23, 0.0)) return false;
  return true;
}

void ExcitationSignal::Redraw(Budget b, const Levels& y, bool draw_u1, bool draw_u2) {
  for (int attempt = 0; attempt < kMaxBudgetAttempts; ++attempt) {
    const double u1 =
        draw_u1 ? DrawValue(options_.u1_zero_probability, options_.u1_full_probability, 0, 100)
                : u1_;
    const double u2 = draw_u2
                          ? DrawValue(options_.u2_zero_probability, options_.u2_full_probability,
                                      options_.u2_low_probability, options_.u2_low_max_pct)
                          : u2_;
    if (WithinBudget(b, y, u1, u2)) {
      u1_ = u1;
      u2_ = u2;
      return;
    }
  }
  // No draw kept the budget: close (high) or open (low) the inputs being drawn.
  const double fallback = b == Budget::kLow ? 100.0 : 0.0;
  if (draw_u1) u1_ = fallback;
  if (draw_u2) u2_ = fallback;
}

std::pair<double, double> ExcitationSignal::Next(const Levels& y) {
  const double highest = std::max({y[0], y[1], y[2]});
  const bool above = highest >= options_.high_watermark_cm;
  const bool empty =
      !above && options_.low_watermark_cm >= 0 && highest <= options_.low_watermark_cm;
  Budget budget = Budget::kNone;
  bool guard = false;
  if (above) {
    budget = Budget::kHigh;
    if (!high_active_ || highest >= high_trigger_level_cm_ + options_.guard_retrigger_cm) {
      guard = true;
      high_active_ = true;
      high_trigger_level_cm_ = highest;
      ++high_guards_;
    }
  } else {
    high_active_ = false;
  }
  if (empty) {
    budget = Budget::kLow;
    if (!low_active_) {
      guard = true;
      low_active_ = true;
      ++low_guards_;
    }
  } else {
    low_active_ = false;
  }
  if (guard) {
    guard_times_s_.push_back(static_cast<double>(step_) * options_.sample_time_s);
    u1_left_ = 0;
    u2_left_ = 0;
  }
  const bool draw_u1 = u1_left_ <= 0;
  const bool draw_u2 = u2_left_ <= 0;
  if (draw_u1 || draw_u2) Redraw(budget, y, draw_u1, draw_u2);
  if (draw_u1) u1_left_ = DrawHoldSamples();
  if (draw_u2) u2_left_ = DrawHoldSamples();
  --u1_left_;
  --u2_left_;
  ++step_;
  return {u1_, u2_};
}

Log GenerateExcitationLog(const PlantParameters& params, const ExcitationOptions& options,
                          ExcitationSummary* summary) {
  ExcitationSignal signal(params, options);  // validates params and options

  SimulatorOptions sim_options;
  sim_options.sample_time_s = options.sample_time_s;
  sim_options.substeps = options.substeps;
  for (SensorOptions& s : sim_options.sensors) {
    s.noise_std_cm = options.noise_std_cm;
    s.quantize = options.quantize;
    s.adc_bits = options.adc_bits;
    s.span_cm = params.tank_height_cm;
  }
  sim_options.seed = Random::Derive(options.seed, kSensorStream);
  Simulator sim(params, sim_options, options.initial_levels_cm, 0.0, 0.0);

  const size_t rows =
      static_cast<size_t>(std::floor(options.duration_s / options.sample_time_s + 1e-9)) + 1;
  Log log;
  for (const char* name : {"t_s", "u1_pct", "u2_pct", "h1_cm", "h2_cm", "h3_cm", "h1_true_cm",
                           "h2_true_cm", "h3_true_cm"}) {
    log.AddColumn(name);
  }
  for (auto& column : log.values) column.reserve(rows);

  Levels y = sim.Measure();
  Levels h = sim.levels();
  for (size_t k = 0; k < rows; ++k) {
    const auto [u1, u2] = signal.Next(y);
    log.values[0].push_back(static_cast<double>(k) * options.sample_time_s);
    log.values[1].push_back(u1);
    log.values[2].push_back(u2);
    for (size_t i = 0; i < 3; ++i) {
      log.values[3 + i].push_back(y[i]);
      log.values[6 + i].push_back(h[i]);
    }
    if (k + 1 < rows) {
      const Sample s = sim.Step(u1, u2);
      y = s.y;
      h = s.h;
    }
  }

  if (summary) {
    ExcitationSummary& out = *summary;
    out = ExcitationSummary{};
    out.samples = rows;
    out.duration_s = log.values[0].back();
    size_t u1_zero = 0, u1_full = 0, u2_zero = 0, u2_high = 0;
    std::array<std::array<size_t, 6>, 3> bands{};
    for (size_t k = 0; k < rows; ++k) {
      u1_zero += log.values[1][k] == 0.0;
      u1_full += log.values[1][k] == 100.0;
      u2_zero += log.values[2][k] == 0.0;
      u2_high += log.values[2][k] >= 50.0;
      for (size_t i = 0; i < 3; ++i) {
        const double level = log.values[6 + i][k];
        const size_t band = std::min<size_t>(5, static_cast<size_t>(std::max(0.0, level) / 10.0));
        ++bands[i][band];
      }
    }
    const double n = static_cast<double>(rows);
    out.u1_zero_fraction = static_cast<double>(u1_zero) / n;
    out.u1_full_fraction = static_cast<double>(u1_full) / n;
    out.u2_zero_fraction = static_cast<double>(u2_zero) / n;
    out.u2_high_fraction = static_cast<double>(u2_high) / n;
    for (size_t i = 0; i < 3; ++i) {
      const std::vector<double>& level = log.values[6 + i];
      out.level_min_cm[i] = *std::min_element(level.begin(), level.end());
      out.level_max_cm[i] = *std::max_element(level.begin(), level.end());
      for (size_t b = 0; b < 6; ++b) {
        out.level_band_fraction[i][b] = static_cast<double>(bands[i][b]) / n;
      }
    }
    out.high_guard_activations = signal.high_guard_activations();
    out.low_guard_activations = signal.low_guard_activations();
    out.guard_times_s = signal.guard_times_s();
    out.hold_times_s = signal.hold_times_s();
    out.spill_cm3 = sim.ledger().spill_cm3;
  }
  return log;
}

LogSidecar MakeExcitationSidecar(const PlantParameters& params, const ExcitationOptions& options,
                                 const Log& log) {
  const std::string description =
      "open-loop excitation: random multi-level steps of u1 and u2, holds " +
      FormatSignificant(options.hold_min_s, 6) + ".." + FormatSignificant(options.hold_max_s, 6) +
      " s, seed " + std::to_string(static_cast<unsigned long long>(options.seed));
  LogSidecar s = MakeLogSidecar(log, "simulator", description);
  s.sample_time_s = options.sample_time_s;
  s.seed = options.seed;
  s.plant_parameters = PlantParametersToJson(params);
  s.generator = ExcitationOptionsToJson(options);
  return s;
}

}  // namespace anfis::plant
