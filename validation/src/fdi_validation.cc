#include "anfis/validation/fdi_validation.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/report/junit.h"
#include "anfis/validation/identification_bound.h"
#include "anfis/validation/noise_bound.h"

namespace anfis::validation {

namespace {

using runtime::ActuatorFault;

std::string Fixed(double v, int digits) { return v < 0 ? "-" : FormatFixedPrintf(v, digits); }

std::string SensorName(int sensor) {
  return sensor < 0 ? "none" : "L" + std::to_string(sensor + 1);
}

double Delay(const FdiRunSummary& s, double t) {
  return t >= 0 && s.fault_at_s >= 0 ? t - s.fault_at_s : -1;
}

std::vector<std::string> CheckRun(const ValidationRun& run, const FdiRunSummary& with) {
  std::vector<std::string> f;
  if (with.alarm != run.expect) {
    f.push_back(std::string("alarm ") + ActuatorFaultName(with.alarm) + ", expected " +
                ActuatorFaultName(run.expect));
  }
  if (with.false_alarms > 0) f.push_back(std::to_string(with.false_alarms) + " false alarm(s)");
  if (with.sensor_alarm != run.expect_sensor) {
    f.push_back("sensor alarm " + SensorName(with.sensor_alarm) + ", expected " +
                SensorName(run.expect_sensor));
  }
  if (run.max_alarm_delay_s >= 0 && run.expect != ActuatorFault::kNone && with.alarm_s >= 0 &&
      Delay(with, with.alarm_s) > run.max_alarm_delay_s + 1e-9) {
    f.push_back("alarm " + Fixed(Delay(with, with.alarm_s), 0) + " s after the fault, limit " +
                Fixed(run.max_alarm_delay_s, 0) + " s");
  }
  if (with.overflowed)
    f.push_back("overflow (" + Fixed(with.total_spill_cm3, 1) + " cm^3 spilled)");
  if (run.max_settle_after_reconfiguration_s >= 0 && with.reconfigured_s >= 0) {
    if (with.settled_s < 0) {
      f.push_back("h3 not within tolerance of its set point at the end");
    } else if (with.settled_s - with.reconfigured_s > run.max_settle_after_reconfiguration_s) {
      f.push_back("h3 settled " + Fixed(with.settled_s - with.reconfigured_s, 0) +
                  " s after reconfiguration, limit " +
                  Fixed(run.max_settle_after_reconfiguration_s, 0) + " s");
    }
  }
  return f;
}

void RunRandomDays(const ValidationSpec& spec, const LoopFdiFactory& factory,
                   ProgressReporter* progress, RandomDaysResult* out) {
  const auto t0 = std::chrono::steady_clock::now();
  const RandomDaysSpec& r = spec.random_days;
  FdiRunOptions quiet = spec.run_options;
  quiet.keep_trace = false;
  out->days = r.count;
  out->hours_per_day = r.day.duration_s / 3600.0;
  out->max_days_with_alarm = r.max_days_with_alarm;
  for (int i = 0; i < r.count; ++i) {
    const std::uint64_t seed = r.seed + static_cast<std::uint64_t>(i);
    const plant::Scenario day = RandomFaultFreeDay(spec.campaign, r.day, seed);
    auto fdi = factory.Make(true);
    const FdiRunSummary s = RunFdiScenario(day, fdi.get(), quiet, nullptr);
    if (s.alarm != ActuatorFault::kNone || s.sensor_alarm >= 0) {
      out->alarms.push_back({seed, s.alarm, s.alarm_s, s.sensor_alarm, s.sensor_alarm_s});
    }
    if (s.overflowed) out->overflows.push_back(seed);
    if (progress != nullptr) {
      progress->Update(static_cast<std::size_t>(i + 1),
                       std::to_string(out->alarms.size()) + " with an alarm");
    }
  }
  if (static_cast<int>(out->alarms.size()) > r.max_days_with_alarm) {
    out->failures.push_back(std::to_string(out->alarms.size()) + " of " + std::to_string(r.count) +
                            " random days with an alarm, limit " +
                            std::to_string(r.max_days_with_alarm));
  }
  for (std::uint64_t seed : out->overflows) {
    out->failures.push_back("random day seed " + std::to_string(seed) + ": overflow");
  }
  if (progress != nullptr) {
    progress->Finish(std::to_string(out->alarms.size()) + " with an alarm");
  }
  out->time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string RandomDayAlarm::Brief() const {
  std::string b = "seed " + std::to_string(seed) + ":";
  if (alarm != ActuatorFault::kNone) {
    b += std::string(" ") + ActuatorFaultName(alarm) + " at " + Fixed(alarm_s, 0) + " s";
  }
  if (sensor_alarm >= 0) {
    b += std::string(alarm != ActuatorFault::kNone ? "," : "") + " sensor alarm " +
         SensorName(sensor_alarm) + " at " + Fixed(sensor_alarm_s, 0) + " s";
  }
  return b;
}

std::string RandomDaysResult::Brief() const {
  std::string b = "random days: " + std::to_string(days) + " x " +
                  FormatSignificant(hours_per_day, 6) + " h, " + std::to_string(alarms.size()) +
                  " with an alarm";
  if (!alarms.empty()) {
    b += " (";
    for (std::size_t i = 0; i < alarms.size(); ++i) b += (i > 0 ? ", " : "") + alarms[i].Brief();
    b += ")";
  }
  if (!overflows.empty()) b += ", " + std::to_string(overflows.size()) + " with an overflow";
  return b + ", limit " + std::to_string(max_days_with_alarm) + ": " +
         (failures.empty() ? "pass" : "FAIL");
}

namespace {

// The faulty run's recorders of both bounds (noise_bound.h, identification_bound.h).
class BoundRecorders : public FdiSampleObserver {
 public:
  BoundRecorders(ReadingsRecorder* readings, ValveFaultRecorder* valve)
      : readings_(readings), valve_(valve) {}
  void OnSample(double t_s, const runtime::FdiInput<double>& in,
                const runtime::FdiOutput<double>& out) override {
    readings_->OnSample(t_s, in, out);
    valve_->OnSample(t_s, in, out);
  }

 private:
  ReadingsRecorder* readings_;
  ValveFaultRecorder* valve_;
};

}  // namespace

ValidationSummary RunValidation(const ValidationSpec& spec, const LoopFdiFactory& factory,
                                void (*progress)(const std::string& line),
                                ProgressReporter* random_days_progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ValidationSummary sum;
  for (const ValidationRun& run : spec.runs) {
    ValidationRunResult r;
    r.run = &run;
    auto with = factory.Make(true);
    const double onset = FirstFaultOnset(run.scenario);
    ReadingsRecorder readings(onset, run.scenario.sim.sample_time_s);
    ValveFaultRecorder valve(FirstValveFaultOnset(run.scenario), run.scenario.sim.sample_time_s);
    BoundRecorders recorders(&readings, &valve);
    r.with_reconfiguration =
        RunFdiScenario(run.scenario, with.get(), spec.run_options, &r.trace, &recorders);
    auto without = factory.Make(false);
    FdiRunOptions quiet = spec.run_options;
    quiet.keep_trace = false;
    r.without_reconfiguration = RunFdiScenario(run.scenario, without.get(), quiet, nullptr);
    if (onset >= 0) {
      auto twin = factory.Make(true);
      r.noise_bound_s =
          ScenarioNoiseBound(run.scenario, readings.readings(), twin.get(), spec.run_options);
      double inflow_max = 0;
      for (const plant::ScenarioEvent& e : run.scenario.events) {
        if (e.type == plant::EventType::kInflow && e.index == 0) {
          inflow_max = std::max(inflow_max, e.q_cm3_s);
        }
      }
      r.identification_bound_s = ScenarioIdentificationBound(run.scenario, valve, inflow_max);
    }
    r.failures = CheckRun(run, r.with_reconfiguration);
    sum.failures += static_cast<int>(r.failures.size());
    if (progress != nullptr) {
      progress(run.scenario.name + ": " + (r.failures.empty() ? "pass" : "FAIL: " + r.failures[0]));
    }
    sum.runs.push_back(std::move(r));
  }
  if (!spec.campaign_path.empty()) {
    sum.campaign_run = true;
    auto fdi = factory.Make(true);
    FdiRunOptions quiet = spec.run_options;
    quiet.keep_trace = false;
    sum.campaign = RunFdiScenario(spec.campaign, fdi.get(), quiet, nullptr);
    sum.campaign_hours = spec.campaign.duration_s / 3600.0;
    if (sum.campaign.alarm != ActuatorFault::kNone) {
      sum.campaign_failures.push_back(std::string("alarm ") +
                                      ActuatorFaultName(sum.campaign.alarm) + " at " +
                                      Fixed(sum.campaign.alarm_s, 0) + " s");
    }
    if (sum.campaign.sensor_alarm >= 0) {
      sum.campaign_failures.push_back("sensor alarm on L" +
                                      std::to_string(sum.campaign.sensor_alarm + 1) + " at " +
                                      Fixed(sum.campaign.sensor_alarm_s, 0) + " s");
    }
    if (sum.campaign.overflowed) sum.campaign_failures.push_back("overflow");
    sum.failures += static_cast<int>(sum.campaign_failures.size());
    if (progress != nullptr) {
      progress(spec.campaign.name + " (" + Fixed(sum.campaign_hours, 1) + " h fault-free): " +
               (sum.campaign_failures.empty() ? "pass" : "FAIL: " + sum.campaign_failures[0]));
    }
    if (spec.random_days.count > 0) {
      sum.random_days_run = true;
      RunRandomDays(spec, factory, random_days_progress, &sum.random_days);
      sum.failures += static_cast<int>(sum.random_days.failures.size());
      if (progress != nullptr) progress(sum.random_days.Brief());
    }
  }
  sum.passed = sum.failures == 0;
  sum.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

std::vector<std::string> ValidationSummary::FailureLines() const {
  std::vector<std::string> lines;
  for (const auto& r : runs) {
    for (const auto& f : r.failures)
      lines.push_back("FAIL " + r.with_reconfiguration.name + ": " + f);
  }
  for (const auto& f : campaign_failures) lines.push_back("FAIL " + campaign.name + ": " + f);
  for (const auto& f : random_days.failures) lines.push_back("FAIL random-days: " + f);
  return lines;
}

std::string ValidationSummary::Table() const {
  using Align = SummaryTable::Align;
  SummaryTable table({{"scenario", Align::kLeft},
                      {"fault at [s]"},
                      {"F_ACT [s]"},
                      {"identified [s]"},
                      {"alarm", Align::kLeft},
                      {"sensor alarm", Align::kLeft},
                      {"alarm [s]"},
                      {"delay [s]"},
                      {"paper delay [s]"},
                      {"noise bound [s]"},
                      {"identification bound [s]"},
                      {"reconfigured [s]"},
                      {"settled [s]"},
                      {"IAE h3 with / without reconf. [cm.s]"},
                      {"peak h1/h2/h3 [cm]"},
                      {"overflow", Align::kLeft},
                      {"result", Align::kLeft}});
  for (const ValidationRunResult& r : runs) {
    const FdiRunSummary& w = r.with_reconfiguration;
    const FdiRunSummary& wo = r.without_reconfiguration;
    table.AddRow(
        {w.name, Fixed(w.fault_at_s, 0), Fixed(w.detection_s, 0), Fixed(w.candidate_s, 0),
         ActuatorFaultName(w.alarm) +
             (w.alarm == r.run->expect
                  ? std::string()
                  : " (expected " + std::string(ActuatorFaultName(r.run->expect)) + ")"),
         SensorName(w.sensor_alarm) +
             (w.sensor_alarm_s >= 0 ? " at " + Fixed(w.sensor_alarm_s, 0) + " s" : ""),
         Fixed(w.alarm_s, 0), Fixed(Delay(w, w.alarm_s), 0), Fixed(r.run->paper_alarm_delay_s, 0),
         Fixed(r.noise_bound_s, 0), Fixed(r.identification_bound_s, 0), Fixed(w.reconfigured_s, 0),
         Fixed(w.settled_s, 0), Fixed(w.iae_h3_cm_s, 0) + " / " + Fixed(wo.iae_h3_cm_s, 0),
         Fixed(w.peak_levels_cm[0], 1) + "/" + Fixed(w.peak_levels_cm[1], 1) + "/" +
             Fixed(w.peak_levels_cm[2], 1),
         w.overflowed ? "yes" : "no", r.failures.empty() ? "pass" : "FAIL: " + r.failures[0]});
  }
  std::string t = table.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact);
  if (campaign_run) {
    t += "\nFault-free campaign: " + campaign.name + ", " + Fixed(campaign_hours, 1) + " h, " +
         std::to_string(campaign.false_alarms) + " false alarm(s), F_ACT set " +
         std::to_string(campaign.f_act_rises_fault_free) + " time(s) (rejected by the MMOs), " +
         "largest detection function " + Fixed(campaign.max_detection_fault_free, 4) + ": " +
         (campaign_failures.empty() ? "pass" : "FAIL: " + campaign_failures[0]) + "\n";
  }
  if (random_days_run) {
    t += "\n" + random_days.Brief() + "\n";
  }
  return t;
}

std::string ValidationSummary::JUnitXml(const std::string& suite_name) const {
  std::vector<JUnitCase> cases;
  for (const auto& r : runs) cases.push_back({r.with_reconfiguration.name, r.failures});
  if (campaign_run) cases.push_back({campaign.name, campaign_failures});
  if (random_days_run) {
    // The failure message lists the days, so that CI names the seeds to reproduce.
    std::vector<std::string> problems = random_days.failures;
    if (!problems.empty()) problems.push_back(random_days.Brief());
    cases.push_back({"random-days", problems});
  }
  return anfis::JUnitXml(suite_name, cases);
}

}  // namespace anfis::validation
