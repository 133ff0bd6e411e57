#include "anfis/validation/validation_spec.h"

#include <string>
#include <utility>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"

namespace anfis::validation {

namespace {

using runtime::ActuatorFault;

ActuatorFault ParseAlarm(const JsonCursor& c) {
  const std::string name = c.Choice({"none", "stuck_at_minimum", "stuck_at_maximum",
                                     "stuck_at_last_position", "controller_failure"});
  for (ActuatorFault f :
       {ActuatorFault::kNone, ActuatorFault::kStuckAtMinimum, ActuatorFault::kStuckAtMaximum,
        ActuatorFault::kStuckAtLastPosition, ActuatorFault::kControllerFailure}) {
    if (name == ActuatorFaultName(f)) return f;
  }
  return ActuatorFault::kNone;
}

RandomDaysSpec ParseRandomDays(const JsonCursor& j, const plant::Scenario& base) {
  j.RequireObject();
  j.RejectUnknownKeys({"count", "seed", "max_days_with_alarm"});
  RandomDaysSpec r;
  r.count = static_cast<int>(j["count"].IntegerInRange(1, 1000));
  // Every day's seed (seed + count - 1) stays <= 2^53 - 1, exact as a JSON number, so that it
  // can be quoted back as the seed of a one-day spec.
  if (j.Has("seed")) {
    r.seed = static_cast<std::uint64_t>(j["seed"].IntegerInRange(0, 9007199254740991LL - 1000));
  }
  r.max_days_with_alarm = static_cast<int>(j["max_days_with_alarm"].IntegerInRange(0, r.count));
  r.day.duration_s = base.duration_s;
  try {
    (void)RandomFaultFreeDay(base, r.day, r.seed);  // the base must carry a random day
  } catch (const Error& e) {
    j.Fail("no random day on this campaign scenario: " + e.where() + ": " + e.what_only());
  }
  return r;
}

}  // namespace

ValidationSpec LoadValidationSpec(const std::string& path) {
  const JsonCursor root = JsonCursor::ParseFile(path);
  root.RequireObject();
  root.RejectUnknownKeys({"schema", "description", "models", "fdi", "iae_window_s",
                          "settle_tolerance_cm", "runs", "false_alarm_campaign"});
  const std::string schema = root["schema"].String();
  if (schema != kValidationSpecSchema) {
    root["schema"].Fail("expected \"" + std::string(kValidationSpecSchema) + "\", found \"" +
                        schema + "\"");
  }
  ValidationSpec spec;
  spec.source = path;
  spec.description = root.StringOr("description", "");
  spec.models_dir = root.StringOr("models", spec.models_dir);
  spec.fdi_path = root.StringOr("fdi", spec.fdi_path);
  if (root.Has("iae_window_s"))
    spec.run_options.iae_window_s = root["iae_window_s"].PositiveNumber();
  if (root.Has("settle_tolerance_cm")) {
    spec.run_options.settle_tolerance_cm = root["settle_tolerance_cm"].PositiveNumber();
  }
  const JsonCursor runs = root["runs"];
  if (runs.Size() == 0) runs.Fail("needs at least one run");
  for (size_t i = 0; i < runs.Size(); ++i) {
    const JsonCursor r = runs[i];
    r.RequireObject();
    r.RejectUnknownKeys({"scenario", "expect", "expect_sensor_alarm", "max_alarm_delay_s",
                         "paper_alarm_delay_s", "max_settle_after_reconfiguration_s"});
    ValidationRun run;
    run.scenario_path = r["scenario"].String();
    try {
      run.scenario = plant::LoadScenario(run.scenario_path);
    } catch (const Error& e) {
      throw Error(r["scenario"].where() + ": " + e.where(), e.what_only());
    }
    if (run.scenario.control.mode != plant::ControlMode::kClosedLoop) {
      r["scenario"].Fail("\"" + run.scenario_path + "\" is not a closed-loop scenario");
    }
    run.expect = ParseAlarm(r["expect"]);
    if (r.Has("expect_sensor_alarm")) {
      run.expect_sensor = static_cast<int>(r["expect_sensor_alarm"].IntegerInRange(1, 3)) - 1;
    }
    if (r.Has("max_alarm_delay_s"))
      run.max_alarm_delay_s = r["max_alarm_delay_s"].NonNegativeNumber();
    if (r.Has("paper_alarm_delay_s")) {
      run.paper_alarm_delay_s = r["paper_alarm_delay_s"].NonNegativeNumber();
    }
    if (r.Has("max_settle_after_reconfiguration_s")) {
      run.max_settle_after_reconfiguration_s =
          r["max_settle_after_reconfiguration_s"].NonNegativeNumber();
    }
    spec.runs.push_back(std::move(run));
  }
  if (root.Has("false_alarm_campaign")) {
    const JsonCursor c = root["false_alarm_campaign"];
    c.RequireObject();
    c.RejectUnknownKeys({"scenario", "min_hours", "random_days"});
    spec.campaign_path = c["scenario"].String();
    try {
      spec.campaign = plant::LoadScenario(spec.campaign_path);
    } catch (const Error& e) {
      throw Error(c["scenario"].where() + ": " + e.where(), e.what_only());
    }
    spec.campaign_min_hours = c.NumberOr("min_hours", spec.campaign_min_hours);
    if (spec.campaign.duration_s / 3600.0 < spec.campaign_min_hours) {
      c["scenario"].Fail("the campaign lasts " +
                         FormatFixedPrintf(spec.campaign.duration_s / 3600.0, 2) +
                         " h, min_hours is " + FormatFixedPrintf(spec.campaign_min_hours, 2));
    }
    if (c.Has("random_days")) spec.random_days = ParseRandomDays(c["random_days"], spec.campaign);
  }
  return spec;
}

}  // namespace anfis::validation
