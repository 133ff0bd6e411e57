// Scenario i of a campaign (campaign_spec.h) as a pure function of (spec, i): what was drawn
// (CampaignDraw), and the ordinary closed-loop scenario built from it, which `anfis simulate` and
// `anfis validate` accept once written (`anfis campaign --emit-scenario i`).
//
// Fault run i (i < fault_runs.count) draws from the stream Random(Random::Derive(seed, i)), in a
// fixed order: rig (noise, lags, ADC bits, plant mismatch), onset, operating point, u2, the
// steps, the disturbance, the fault's sensor and size, and the simulator's noise seed. Its class
// is classes[i mod classes.size()], so every class gets its share of any prefix of the runs.
// Day j = i - fault_runs.count is RandomFaultFreeDay(rig, days.day, days.seed + j) on the base
// rig (or a rig drawn like a fault run's with vary_rig), its noise seed reduced to 53 bits like
// every seed of a campaign scenario, so that a written scenario holds it exactly.
//
// The worst-case search (campaign_worst.h) keeps a draw's discrete choices and moves its
// continuous values (CampaignDraw::Continuous) inside the spec's ranges.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "anfis/plant/scenario.h"
#include "anfis/validation/campaign_spec.h"

namespace anfis::validation {

struct DrawnRig {
  double noise_std_cm = -1;  // -1: the base rig's
  double cv1_lag_s = -1;
  double cv2_lag_s = -1;
  int adc_bits = -1;
  // 1 + U[-f, f] factors of A1, A2, A3, beta12, beta23, beta3, k1, k2 (1: the base plant).
  std::array<double, 8> mismatch{1, 1, 1, 1, 1, 1, 1, 1};
};

struct DrawnStep {
  bool present = false;
  double time_s = 0;   // lead before / delay after the onset
  double size_cm = 0;  // signed
};

struct DrawnDisturbance {
  bool present = false;
  bool drain = false;
  int tank = 0;        // 0..2
  double start_s = 0;  // relative to the onset
  double length_s = 0;
  double inflow_cm3_s = 0;
};

struct CampaignDraw {
  std::uint64_t index = 0;
  bool day = false;
  std::uint64_t day_seed = 0;  // days: the RandomFaultFreeDay seed
  CampaignFault fault = CampaignFault::kNone;
  int sensor = -1;  // sensor faults: 0..2
  DrawnRig rig;
  double onset_s = 0;
  double h3_cm = 20;
  double u2_held_pct = 10;
  DrawnStep step_before, step_after;
  DrawnDisturbance disturbance;
  double sensor_value = 0;  // bias (cm) or drift rate (cm/s), signed
  std::uint64_t sim_seed = 1;

  // The continuous values the worst-case search moves, with their bounds from the spec; fixed
  // parameters and absent steps or disturbances are left out. Set() clamps into the bounds.
  struct Continuous {
    std::vector<double> x, lo, hi;
    std::vector<std::string> names;
  };
  Continuous GetContinuous(const CampaignSpec& spec) const;
  void SetContinuous(const CampaignSpec& spec, const std::vector<double>& x);
};

// Throws Error when i >= spec.scenario_count().
CampaignDraw DrawCampaignScenario(const CampaignSpec& spec, std::uint64_t i);

// The closed-loop scenario of a draw: the base rig with the drawn variations (the plant inline
// when mismatched), set points, the fault and the disturbance. Its name is
// "campaign-<i>-<class>" (days: "campaign-<i>-day-<seed>") and its description lists the draw.
plant::Scenario BuildCampaignScenario(const CampaignSpec& spec, const CampaignDraw& draw);

// A one-line account of the draw for descriptions and reports.
std::string DescribeDraw(const CampaignDraw& draw);

}  // namespace anfis::validation
