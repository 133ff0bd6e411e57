// Open-loop excitation: the training data the paper's observers learn from ("experimental open
// loop data with outputs for known inputs", section V), made by driving the simulator with
// multi-level random steps of u1 and u2.
//
// Signal. u1 and u2 each hold a value for a time drawn log-uniformly in [hold_min_s,
// hold_max_s] (rounded to whole samples; the two inputs switch independently, so their steps
// are not collinear). A new u1 is exactly 0 % with probability u1_zero_probability, exactly
// 100 % with u1_full_probability, otherwise uniform in [0, 100] %; likewise u2, which also has a
// low range [0, u2_low_max_pct] drawn with u2_low_probability (the paper's results scenario
// holds u2 at 10 %, and a low u2 leaves room for the low levels). The atoms at 0 %
// and 100 % are there because the multiple-model observers later run the observers with u1
// forced to 0 % and 100 % (stuck at minimum / controller failure, stuck at maximum), so the
// data must hold those inputs at many level combinations. The default hold range 10 s..1000 s
// spans the plant's time constants: eq. (1) linearised at the paper's operating point (h3 =
// 20 cm, u2 = 10 %) has time constants of about 11 s and 33 s (the interaction modes between
// the tanks) and about 1080 s (the whole chain draining through V3); the longest holds come
// within a time constant of a steady state, the shortest excite the fast modes only.
//
// Guard. The excitation is open loop, but a real operator would not let the tanks overflow:
// whenever a measured level reaches high_watermark_cm the current holds end and new values are
// drawn (by rejection from the same distribution) under an inflow budget computed from the
// measured levels with eq. (1)'s flows: k1 u1 + k2 u2 <= f q3 (the stored volume falls), and
// for the high tank, k1 u1 <= f q12 (tank 1), k1 u1 <= f q23 (tank 2) or k2 u2 <= f (q3 - q23)
// (tank 3), f = guard_inflow_fraction. While a level stays above the watermark every new value
// obeys the budget, and the guard acts again each time the level climbs guard_retrigger_cm
// higher. Symmetrically, when every measured level is at or below low_watermark_cm, the holds
// end and the next values must bring at least low_guard_min_inflow_cm3_s, so the log does not
// sit at empty tanks for a whole long hold (it still passes through low levels: draining to
// there is the physical effect of a stuck-at-minimum valve).
//
// Log. Rows at t = 0, dt, ..., duration (log.h's convention: the commands of row k act during
// [t_k, t_k + dt)), columns t_s,u1_pct,u2_pct,h1_cm,h2_cm,h3_cm (measured levels, with the
// configured sensor noise and 4-20 mA quantisation) and h1_true_cm,h2_true_cm,h3_true_cm.
// Everything is seeded through anfis::Random: same options, same log, bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/core/log/log_sidecar.h"
#include "anfis/core/util/random.h"
#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis {
class JsonCursor;
}

namespace anfis::plant {

struct ExcitationOptions {
  double duration_s = 4 * 3600.0;     // length of the log (rows at 0, dt, ..., duration)
  double sample_time_s = 1.0;         // log and simulator sample time
  int substeps = 10;                  // RK4 steps per sample in the simulator
  double hold_min_s = 10.0;           // shortest hold: the fast interaction time constants
  double hold_max_s = 1000.0;         // longest hold: beyond tank 3's time constant
  double u1_zero_probability = 0.2;   // a new u1 is exactly 0 % (CV1 closed)
  double u1_full_probability = 0.25;  // a new u1 is exactly 100 % (guards cut these holds short)
  double u2_zero_probability = 0.3;   // a new u2 is exactly 0 % (CV2 closed)
  double u2_full_probability = 0.05;  // a new u2 is exactly 100 %
  double u2_low_probability = 0.35;   // a new u2 is uniform in [0, u2_low_max_pct]
  double u2_low_max_pct = 15.0;       // top of that low range (the paper holds u2 at 10 %)
  double u_resolution_pct = 0.1;      // other values uniform in [0, 100] rounded to this; 0 = exact
  double high_watermark_cm = 55.0;    // a measured level here ends the holds (tank top 60 cm)
  double guard_inflow_fraction = 0.8;  // f: inflow budget as a fraction of the outflow, (0, 1)
  double guard_retrigger_cm = 0.5;     // still rising this far above the last guard: act again
  double low_watermark_cm = 1.0;       // every level at or below this ends the holds; < 0: off
  double low_guard_min_inflow_cm3_s = 40.0;  // inflow of the values drawn after a low guard
  Levels initial_levels_cm{0, 0, 0};         // true levels at t = 0 (valves start closed)
  double noise_std_cm = 0.05;                // Gaussian level sensor noise (standard deviation)
  bool quantize = true;    // 4-20 mA transmitter read by an ADC over 0..tank height
  int adc_bits = 12;       // ADC resolution
  std::uint64_t seed = 1;  // one seed for the signal and the sensor noise

  bool IsValid(std::string* error) const;
};

// Deterministic JSON of every field (the sidecar's "generator" member) and its validated
// inverse, so that a sidecar is enough to regenerate its log.
nlohmann::ordered_json ExcitationOptionsToJson(const ExcitationOptions& o);
ExcitationOptions ParseExcitationOptions(const JsonCursor& json);

struct ExcitationSummary {
  size_t samples = 0;            // rows of the log
  double duration_s = 0;         // time of the last row
  double u1_zero_fraction = 0;   // fraction of rows with u1 = 0 %
  double u1_full_fraction = 0;   // fraction of rows with u1 = 100 %
  double u2_zero_fraction = 0;   // fraction of rows with u2 = 0 %
  double u2_high_fraction = 0;   // fraction of rows with u2 >= 50 %
  Levels level_min_cm{0, 0, 0};  // true levels
  Levels level_max_cm{0, 0, 0};
  // Fraction of rows with the true level of tank i in [10 j, 10 (j + 1)) cm (60 cm in band 5).
  std::array<std::array<double, 6>, 3> level_band_fraction{};
  int high_guard_activations = 0;
  int low_guard_activations = 0;
  std::vector<double> guard_times_s;  // times at which a guard ended the holds
  std::vector<double> hold_times_s;   // every hold drawn, u1 and u2 (s, whole samples)
  double spill_cm3 = 0;               // overflow; 0 when the guard works

  std::string BriefReport() const;
};

// The signal generator alone: decides the valve commands from the measured levels, sample by
// sample. GenerateExcitationLog() drives the simulator with it.
class ExcitationSignal {
 public:
  // Throws Error when the parameters or options are invalid.
  ExcitationSignal(const PlantParameters& params, const ExcitationOptions& options);

  // The commands (u1, u2) in % for the next sample, given the levels measured now.
  std::pair<double, double> Next(const Levels& measured_cm);

  // Statistics so far: every hold drawn (s), the times at which a guard acted (a call's time is
  // its index times sample_time_s), and the activation counts.
  const std::vector<double>& hold_times_s() const { return hold_times_s_; }
  const std::vector<double>& guard_times_s() const { return guard_times_s_; }
  int high_guard_activations() const { return high_guards_; }
  int low_guard_activations() const { return low_guards_; }

 private:
  enum class Budget { kNone, kHigh, kLow };
  // 0 % with zero_p, 100 % with full_p, uniform in [0, low_max] with low_p, else in [0, 100].
  double DrawValue(double zero_p, double full_p, double low_p, double low_max);
  long long DrawHoldSamples();
  // True when (u1, u2) keeps the budget for the measured levels.
  bool WithinBudget(Budget b, const Levels& y, double u1, double u2) const;
  // Draws u1 (draw_u1) and/or u2 under the budget; the other keeps its value.
  void Redraw(Budget b, const Levels& y, bool draw_u1, bool draw_u2);

  PlantParameters params_;
  ExcitationOptions options_;
  Random random_;
  long long step_ = 0;
  double u1_ = 0, u2_ = 0;
  long long u1_left_ = 0, u2_left_ = 0;  // samples left in the current holds
  bool high_active_ = false;
  double high_trigger_level_cm_ = 0;
  bool low_active_ = false;
  int high_guards_ = 0, low_guards_ = 0;
  std::vector<double> hold_times_s_;
  std::vector<double> guard_times_s_;
};

// Runs the simulator open loop with ExcitationSignal. `summary` may be null.
Log GenerateExcitationLog(const PlantParameters& params, const ExcitationOptions& options,
                          ExcitationSummary* summary = nullptr);

// The sidecar for such a log: source "simulator", the seed, the plant parameters
// (PlantParametersToJson) and the options (ExcitationOptionsToJson).
LogSidecar MakeExcitationSidecar(const PlantParameters& params, const ExcitationOptions& options,
                                 const Log& log);

}  // namespace anfis::plant
