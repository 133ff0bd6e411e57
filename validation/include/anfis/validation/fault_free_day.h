// Random fault-free days for the false-alarm campaign of the FDI validation (fdi_validation.h):
// one fixed 24 h scenario is a single sample, so the validator also runs N days drawn here from
// seeds and counts the days with an alarm.
//
// RandomFaultFreeDay(base, options, seed) keeps everything of `base` that describes the rig and
// its control (plant, sensors and their noise, valve lags, sample time, initial condition, gains,
// u2_held_pct, IAE start) and replaces the duration, the simulator seed (sensor noise, derived
// from `seed`), the set points and the events:
//  - set points: options.first_set_point_cm at t = 0, then after every U[lo, hi] whole minutes
//    a new one, a whole number of cm drawn uniformly in [set_point_min_cm, set_point_max_cm]
//    (it may repeat the one in force);
//  - disturbances, one at a time: the cursor starts at first_disturbance_after_s; each
//    disturbance starts a gap of U[lo, hi] whole minutes after the cursor, lasts U[lo, hi] whole
//    minutes and moves the cursor to its end. Tank 1..3 uniform; a fair coin picks an inflow
//    (q drawn from inflow_levels_cm3_s, then q = 0 at its end) or a drain (open, then close);
//  - nothing (set point change or disturbance end) later than duration_s - end_margin_s, so that
//    an alarm an event provokes is still inside the run.
// No fault is injected: any alarm raised on such a day is a false alarm.
//
// Deterministic: the schedule comes from anfis::Random streams derived from `seed` (never a
// std:: distribution), so the same seed gives the same day on every platform. Units: s, min
// (named so), cm, cm^3/s. The returned Scenario owns its data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "anfis/plant/scenario.h"

namespace anfis::validation {

struct RandomDayOptions {
  // Length of the day, s (a whole number of the base's samples).
  double duration_s = 86400;
  // h3 set point at t = 0, cm.
  double first_set_point_cm = 20;
  // Later set points: whole cm drawn uniformly in [set_point_min_cm, set_point_max_cm].
  int set_point_min_cm = 15;
  int set_point_max_cm = 25;
  // A set point change every U[lo, hi] whole minutes.
  int set_point_every_lo_min = 40;
  int set_point_every_hi_min = 80;
  // Where the gap before the first disturbance starts, s.
  double first_disturbance_after_s = 1200;
  // Gap before each disturbance, U[lo, hi] whole minutes.
  int disturbance_gap_lo_min = 20;
  int disturbance_gap_hi_min = 60;
  // Length of each disturbance, U[lo, hi] whole minutes.
  int disturbance_length_lo_min = 5;
  int disturbance_length_hi_min = 15;
  // Inflow disturbance rates, cm^3/s, one drawn uniformly per inflow.
  std::vector<double> inflow_levels_cm3_s{5, 10, 15};
  // No set point change or disturbance end later than duration_s - end_margin_s, s.
  double end_margin_s = 400;

  bool IsValid(std::string* error) const;
};

// "random-day-<seed>", the name of the day RandomFaultFreeDay(..., seed) returns.
std::string RandomDayName(std::uint64_t seed);

// The day of `seed` on the rig and control of `base` (see above). Throws Error when the options
// are invalid or the result is not a valid scenario (e.g. a duration that is not a whole number
// of base's samples, a set point outside base's tanks).
plant::Scenario RandomFaultFreeDay(const plant::Scenario& base, const RandomDayOptions& options,
                                   std::uint64_t seed);

}  // namespace anfis::validation
