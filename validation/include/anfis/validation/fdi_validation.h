// Closed-loop validation of the FDI against the simulated rig (issue 4 section 3): a validation
// spec (JSON, schema "anfis.validation/1", docs/fdi.md) lists scenarios, the alarm each must raise
// and its pass criteria; the validator runs each scenario twice with the FDI in the loop (with the
// eq. (24) reconfiguration, and with it disabled, for the IAE comparison) plus an optional long
// fault-free campaign, and says which criteria failed.
//
// Criteria per run: the alarm is the expected one (none for a fault-free run), no false alarm,
// alarm delay after the fault <= max_alarm_delay_s, no overflow with reconfiguration, and after
// reconfiguration h3 within settle_tolerance_cm of its set point no later than
// max_settle_after_reconfiguration_s. The fault-free campaign must last >= min_hours and raise no
// alarm. Its optional random days (false_alarm_campaign.random_days) run `count` fault-free days
// drawn by RandomFaultFreeDay (fault_free_day.h) on the campaign scenario's rig, seeds seed,
// seed + 1, ..., each as long as the campaign scenario; they fail when more than
// max_days_with_alarm days raise an alarm (actuator or sensor) or any day overflows. A failing
// day is reproduced from its seed alone. Units: s, cm, cm.s (IAE).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "anfis/core/log/log.h"
#include "anfis/plant/scenario.h"
#include "anfis/report/progress.h"
#include "anfis/validation/fault_free_day.h"
#include "anfis/validation/fdi_loop.h"
#include "anfis/validation/validation_spec.h"

namespace anfis::validation {

struct ValidationRunResult {
  const ValidationRun* run = nullptr;
  FdiRunSummary with_reconfiguration;
  FdiRunSummary without_reconfiguration;
  std::vector<std::string> failures;  // empty: passed
  Log trace;                          // with reconfiguration
  // The delay the sensor noise allows after the first fault (noise_bound.h, alpha 1e-7), s; -1
  // without a fault or when not reached before the alarm.
  double noise_bound_s = -1;
  // The delay a tank-1 disturbance of the rig's size allows for naming a valve fault
  // (identification_bound.h, alpha 1e-7; the scenario's own inflows into tank 1 counted), s; -1
  // without a valve fault or when not reached before the alarm.
  double identification_bound_s = -1;
};

// One random day that raised an alarm. Times in s, -1 when that alarm did not happen.
struct RandomDayAlarm {
  std::uint64_t seed = 0;
  runtime::ActuatorFault alarm = runtime::ActuatorFault::kNone;
  double alarm_s = -1;
  int sensor_alarm = -1;  // sensor 0..2
  double sensor_alarm_s = -1;

  // "seed 7: stuck_at_last_position at 52118 s" (and/or "sensor alarm L2 at 3600 s").
  std::string Brief() const;
};

struct RandomDaysResult {
  int days = 0;                          // days run
  double hours_per_day = 0;              // length of each day, h
  int max_days_with_alarm = 0;           // the spec's bound
  std::vector<RandomDayAlarm> alarms;    // the days with an alarm, in seed order
  std::vector<std::uint64_t> overflows;  // seeds of the days with spill
  std::vector<std::string> failures;     // empty: passed
  double time_s = 0;                     // wall time of the days

  // "random days: 30 x 24 h, 2 with an alarm (seed 7: ..., seed 19: ...), limit 2: pass"
  std::string Brief() const;
};

struct ValidationSummary {
  std::vector<ValidationRunResult> runs;
  bool campaign_run = false;
  FdiRunSummary campaign;
  double campaign_hours = 0;
  std::vector<std::string> campaign_failures;
  bool random_days_run = false;
  RandomDaysResult random_days;
  bool passed = false;
  int failures = 0;
  double time_s = 0;

  // The table of the runs against the paper (Markdown).
  std::string Table() const;
  // One "FAIL <run>: <criterion>" line per failed criterion (runs, campaign, random days).
  std::vector<std::string> FailureLines() const;
  // JUnit XML (one testcase per run, one for the campaign, one "random-days").
  std::string JUnitXml(const std::string& suite_name) const;
};

// Factory of a fresh FDI for one run, with the eq. (24) reconfiguration on or off.
class LoopFdiFactory {
 public:
  virtual ~LoopFdiFactory() = default;
  virtual std::unique_ptr<LoopFdi> Make(bool reconfigure) const = 0;
};

// Runs everything; `progress` (may be null) gets one line per finished run and one for the random
// days. `random_days_progress` (may be null; not owned) counts the random days as they finish
// (total = the spec's count) and is finished after the last.
ValidationSummary RunValidation(const ValidationSpec& spec, const LoopFdiFactory& factory,
                                void (*progress)(const std::string& line) = nullptr,
                                ProgressReporter* random_days_progress = nullptr);

}  // namespace anfis::validation
