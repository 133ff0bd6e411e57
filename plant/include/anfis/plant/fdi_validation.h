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
// alarm. Units: s, cm, cm.s (IAE).
#pragma once

#include <string>
#include <vector>

#include "anfis/core/log.h"
#include "anfis/plant/fdi_loop.h"
#include "anfis/plant/scenario.h"

namespace anfis::plant {

inline constexpr char kValidationSpecSchema[] = "anfis.validation/1";

struct ValidationRun {
  std::string scenario_path;
  Scenario scenario;
  runtime::ActuatorFault expect = runtime::ActuatorFault::kNone;
  double max_alarm_delay_s = -1;                   // -1: not checked
  double paper_alarm_delay_s = -1;                 // the paper's figure, for the table (-1: none)
  double max_settle_after_reconfiguration_s = -1;  // -1: not checked
  int expect_sensor = -1;  // the sensor alarm expected (0..2; JSON 1..3), -1: none
};

struct ValidationSpec {
  std::string source;
  std::string description;
  std::string models_dir = "models/observers";
  std::string fdi_path = "models/fdi.json";
  FdiRunOptions run_options;
  std::vector<ValidationRun> runs;
  // Fault-free campaign (optional): one long scenario, no alarm allowed.
  std::string campaign_path;  // "" = none
  Scenario campaign;
  double campaign_min_hours = 24;
};

ValidationSpec LoadValidationSpec(const std::string& path);

struct ValidationRunResult {
  const ValidationRun* run = nullptr;
  FdiRunSummary with_reconfiguration;
  FdiRunSummary without_reconfiguration;
  std::vector<std::string> failures;  // empty: passed
  Log trace;                          // with reconfiguration
};

struct ValidationSummary {
  std::vector<ValidationRunResult> runs;
  bool campaign_run = false;
  FdiRunSummary campaign;
  double campaign_hours = 0;
  std::vector<std::string> campaign_failures;
  bool passed = false;
  int failures = 0;
  double time_s = 0;

  // The table of the runs against the paper (Markdown).
  std::string Table() const;
  // JUnit XML (one testcase per run and one for the campaign).
  std::string JUnitXml(const std::string& suite_name) const;
};

// Factory of a fresh FDI for one run, with the eq. (24) reconfiguration on or off.
class LoopFdiFactory {
 public:
  virtual ~LoopFdiFactory() = default;
  virtual std::unique_ptr<LoopFdi> Make(bool reconfigure) const = 0;
};

// Runs everything; `progress` (may be null) gets one line per finished run.
ValidationSummary RunValidation(const ValidationSpec& spec, const LoopFdiFactory& factory,
                                void (*progress)(const std::string& line) = nullptr);

}  // namespace anfis::plant
