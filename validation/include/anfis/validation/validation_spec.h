// The validation spec (JSON, schema "anfis.validation/1", docs/fdi.md): the scenarios the FDI is
// run on in closed loop, the alarm each must raise and its pass criteria, and the optional
// fault-free campaign with its random days. LoadValidationSpec validates every key and throws
// anfis::Error naming the file and the JSON pointer of the first problem; the scenarios it names
// are loaded (and must be closed-loop ones) before anything runs. The validator is
// fdi_validation.h. Units: s, cm.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "anfis/plant/scenario.h"
#include "anfis/runtime/fdi_logic.h"
#include "anfis/validation/fault_free_day.h"
#include "anfis/validation/fdi_loop.h"

namespace anfis::validation {

inline constexpr char kValidationSpecSchema[] = "anfis.validation/1";

struct ValidationRun {
  std::string scenario_path;
  plant::Scenario scenario;
  runtime::ActuatorFault expect = runtime::ActuatorFault::kNone;
  double max_alarm_delay_s = -1;                   // -1: not checked
  double paper_alarm_delay_s = -1;                 // the paper's figure, for the table (-1: none)
  double max_settle_after_reconfiguration_s = -1;  // -1: not checked
  int expect_sensor = -1;  // the sensor alarm expected (0..2; JSON 1..3), -1: none
};

struct RandomDaysSpec {
  int count = 0;                // days to run; 0 = none (a spec gives 1..1000)
  std::uint64_t seed = 1;       // day i has seed + i
  int max_days_with_alarm = 0;  // regression bound on the days with an alarm
  RandomDayOptions day;         // the loader sets day.duration_s to the campaign's duration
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
  plant::Scenario campaign;
  double campaign_min_hours = 24;
  RandomDaysSpec random_days;  // only with a campaign
};

ValidationSpec LoadValidationSpec(const std::string& path);

}  // namespace anfis::validation
