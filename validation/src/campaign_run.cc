#include "anfis/validation/campaign_run.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "anfis/core/util/error.h"
#include "anfis/runtime/fdi_decision.h"
#include "anfis/validation/identification_bound.h"
#include "anfis/validation/noise_bound.h"

namespace anfis::validation {

namespace {

using runtime::ActuatorFault;

CampaignAlarm FromActuator(ActuatorFault a) {
  switch (a) {
    case ActuatorFault::kNone:
      return CampaignAlarm::kNone;
    case ActuatorFault::kStuckAtMinimum:
      return CampaignAlarm::kStuckAtMinimum;
    case ActuatorFault::kStuckAtMaximum:
      return CampaignAlarm::kStuckAtMaximum;
    case ActuatorFault::kStuckAtLastPosition:
      return CampaignAlarm::kStuckAtLastPosition;
    case ActuatorFault::kControllerFailure:
      return CampaignAlarm::kControllerFailure;
  }
  return CampaignAlarm::kNone;
}

CampaignAlarm FromSensor(int s) {
  return s == 0   ? CampaignAlarm::kSensor1
         : s == 1 ? CampaignAlarm::kSensor2
                  : CampaignAlarm::kSensor3;
}

ActuatorFault ExpectedActuator(CampaignFault f) {
  switch (f) {
    case CampaignFault::kStuckAtMinimum:
      return ActuatorFault::kStuckAtMinimum;
    case CampaignFault::kStuckAtMaximum:
      return ActuatorFault::kStuckAtMaximum;
    case CampaignFault::kStuckAtLastPosition:
      return ActuatorFault::kStuckAtLastPosition;
    case CampaignFault::kControllerFailure:
      return ActuatorFault::kControllerFailure;
    default:
      return ActuatorFault::kNone;
  }
}

// Accumulates a record's figures sample by sample (see campaign_run.h).
class RecordObserver : public FdiSampleObserver {
 public:
  RecordObserver(CampaignRecord* r, const runtime::FdiParameters<double>& p, double ts,
                 double ignore_first_s)
      : r_(r),
        p_(p),
        ts_(ts),
        ignore_first_s_(ignore_first_s),
        onset_(r->onset_s < 0 ? std::numeric_limits<double>::infinity() : r->onset_s),
        expected_(ExpectedCampaignAlarm(r->fault, r->sensor)),
        expected_actuator_(ExpectedActuator(r->fault)),
        readings_(onset_, ts),
        valve_(IsValveFault(r->fault) && r->onset_s >= 0 ? r->onset_s : -1, ts) {}

  void OnSample(double t, const runtime::FdiInput<double>& in,
                const runtime::FdiOutput<double>& out) override {
    const bool post = t >= onset_ - 1e-9 * ts_;
    // F_ACT, the detection signal.
    const bool f_act_rose = out.f_act && !f_act_before_;
    f_act_before_ = out.f_act;
    // Alarms: the actuator alarm and the sensor alarm latch; each rising is one alarm.
    std::vector<CampaignAlarm> raised;
    if (out.alarm != ActuatorFault::kNone && alarm_before_ == ActuatorFault::kNone) {
      raised.push_back(FromActuator(out.alarm));
    }
    alarm_before_ = out.alarm;
    if (out.failed_sensor >= 0 && sensor_before_ < 0)
      raised.push_back(FromSensor(out.failed_sensor));
    sensor_before_ = out.failed_sensor;
    const bool any_up = out.alarm != ActuatorFault::kNone || out.failed_sensor >= 0;
    const bool right_up = expected_ != CampaignAlarm::kNone &&
                          (FromActuator(out.alarm) == expected_ ||
                           (out.failed_sensor >= 0 && FromSensor(out.failed_sensor) == expected_));
    const bool wrong_up =
        (out.alarm != ActuatorFault::kNone && FromActuator(out.alarm) != expected_) ||
        (out.failed_sensor >= 0 && FromSensor(out.failed_sensor) != expected_);
    readings_.OnSample(t, in, out);
    valve_.OnSample(t, in, out);
    if (!post) {
      ++pre_samples_;
      if (out.f_act) ++pre_f_act_;
      if (any_up) ++pre_alarm_;
      if (f_act_rose) ++r_->f_act_rises_fault_free;
      for (CampaignAlarm a : raised) r_->false_alarms.push_back({a, t});
      if (t >= ignore_first_s_) Closeness(out);
      return;
    }
    ++post_samples_;
    if (out.f_act) {
      ++post_f_act_;
      if (r_->f_act_s < 0) r_->f_act_s = t;
      if (f_act_rose || last_f_act_edge_ < 0) last_f_act_edge_ = t;
    }
    if (expected_actuator_ != ActuatorFault::kNone && r_->identified_s < 0 &&
        out.candidate == expected_actuator_) {
      r_->identified_s = t;
    }
    if (!raised.empty() && r_->alarm == CampaignAlarm::kNone) {
      r_->alarm = raised.front();
      r_->alarm_s = t;
    }
    if (right_up) {
      ++post_right_;
      if (!right_before_) last_right_edge_ = t;
    }
    right_before_ = right_up;
    if (wrong_up) ++post_wrong_;
  }

  // The readings from the onset up to the first alarm (noise_bound.h).
  const std::vector<std::array<double, 3>>& readings() const { return readings_.readings(); }
  const ValveFaultRecorder& valve_recorder() const { return valve_; }

  void Finish() {
    if (pre_samples_ > 0) {
      r_->r_fd = static_cast<double>(pre_f_act_) / static_cast<double>(pre_samples_);
      r_->r_fi = static_cast<double>(pre_alarm_) / static_cast<double>(pre_samples_);
    }
    if (post_samples_ > 0) {
      r_->r_td = static_cast<double>(post_f_act_) / static_cast<double>(post_samples_);
      r_->r_ti = static_cast<double>(post_right_) / static_cast<double>(post_samples_);
      r_->r_mi = static_cast<double>(post_wrong_) / static_cast<double>(post_samples_);
    }
    if (last_f_act_edge_ >= 0) r_->t_dt_s = last_f_act_edge_ - onset_;
    if (last_right_edge_ >= 0) r_->t_it_s = last_right_edge_ - onset_;
    const double conf = std::max<double>(1, p_.confirmation.persistence);
    const double sens = std::max<double>(1, p_.sensor_alarms.persistence);
    r_->actuator_closeness = std::min(1.0, max_detection_ratio_) +
                             std::min(1.0, static_cast<double>(longest_candidate_) / conf);
    r_->sensor_closeness = std::min(1.0, max_sensor_ratio_) +
                           std::min(1.0, static_cast<double>(longest_sensor_) / sens);
  }

 private:
  void Closeness(const runtime::FdiOutput<double>& out) {
    const double threshold = p_.actuator.eta_a_threshold;
    if (threshold > 0 && std::isfinite(out.detection)) {
      max_detection_ratio_ = std::max(max_detection_ratio_, out.detection / threshold);
    }
    candidate_run_ = out.candidate != ActuatorFault::kNone ? candidate_run_ + 1 : 0;
    longest_candidate_ = std::max(longest_candidate_, candidate_run_);
    int pattern = -1, patterns = 0;
    for (int s = 0; s < runtime::kFdiNumSensors; ++s) {
      double smallest = std::numeric_limits<double>::infinity();
      for (int i = 0; i < runtime::kFdiNumStates; ++i) {
        const int m = runtime::DecisionFunctionFor(i, s);
        const double th = p_.sensor_alarms.threshold[i][m];
        const double v = out.sensor[i].eta[m];
        smallest = std::min(smallest, std::isfinite(v) && th > 0 ? v / th : 0.0);
      }
      max_sensor_ratio_ = std::max(max_sensor_ratio_, smallest);
      if (smallest > 1) {
        pattern = s;
        ++patterns;
      }
    }
    sensor_run_ = (patterns == 1 && (sensor_run_ == 0 || pattern == sensor_pattern_))
                      ? sensor_run_ + 1
                  : patterns == 1 ? 1
                                  : 0;
    sensor_pattern_ = pattern;
    longest_sensor_ = std::max(longest_sensor_, sensor_run_);
  }

  CampaignRecord* r_;
  const runtime::FdiParameters<double>& p_;
  double ts_, ignore_first_s_, onset_;
  CampaignAlarm expected_;
  ActuatorFault expected_actuator_;
  bool f_act_before_ = false, right_before_ = false;
  ActuatorFault alarm_before_ = ActuatorFault::kNone;
  int sensor_before_ = -1;
  long long pre_samples_ = 0, pre_f_act_ = 0, pre_alarm_ = 0;
  long long post_samples_ = 0, post_f_act_ = 0, post_right_ = 0, post_wrong_ = 0;
  double last_f_act_edge_ = -1, last_right_edge_ = -1;
  double max_detection_ratio_ = 0, max_sensor_ratio_ = 0;
  long long candidate_run_ = 0, longest_candidate_ = 0;
  long long sensor_run_ = 0, longest_sensor_ = 0;
  int sensor_pattern_ = -1;
  ReadingsRecorder readings_;
  ValveFaultRecorder valve_;
};

}  // namespace

const char* CampaignAlarmName(CampaignAlarm a) {
  switch (a) {
    case CampaignAlarm::kNone:
      return "none";
    case CampaignAlarm::kStuckAtMinimum:
      return "stuck_at_minimum";
    case CampaignAlarm::kStuckAtMaximum:
      return "stuck_at_maximum";
    case CampaignAlarm::kStuckAtLastPosition:
      return "stuck_at_last_position";
    case CampaignAlarm::kControllerFailure:
      return "controller_failure";
    case CampaignAlarm::kSensor1:
      return "sensor_L1";
    case CampaignAlarm::kSensor2:
      return "sensor_L2";
    case CampaignAlarm::kSensor3:
      return "sensor_L3";
  }
  return "unknown";
}

CampaignAlarm ParseCampaignAlarm(const std::string& name) {
  for (int k = 0; k < kCampaignAlarmCount; ++k) {
    const auto a = static_cast<CampaignAlarm>(k);
    if (name == CampaignAlarmName(a)) return a;
  }
  throw Error("alarm", "\"" + name + "\" is not an alarm");
}

CampaignAlarm ExpectedCampaignAlarm(CampaignFault fault, int sensor) {
  if (IsSensorFault(fault))
    return sensor >= 0 && sensor < 3 ? FromSensor(sensor) : CampaignAlarm::kNone;
  return FromActuator(ExpectedActuator(fault));
}

CampaignRecord RunCampaignScenario(const CampaignSpec& spec, const CampaignDraw& draw,
                                   const CampaignFdiFactory& factory) {
  const plant::Scenario s = BuildCampaignScenario(spec, draw);
  CampaignRecord r;
  r.index = draw.index;
  r.day = draw.day;
  r.day_seed = draw.day_seed;
  r.fault = draw.day ? CampaignFault::kNone : draw.fault;
  r.sensor = draw.sensor;
  r.onset_s = draw.day || draw.fault == CampaignFault::kNone ? -1 : draw.onset_s;
  r.duration_s = s.duration_s;
  r.h3_cm = s.control.set_points.front().h3_cm;
  FdiRunOptions options;
  options.keep_trace = false;
  options.iae_window_s = spec.fault_runs.after_onset_s;
  RecordObserver observer(&r, factory.params(), s.sim.sample_time_s, options.ignore_first_s);
  std::unique_ptr<LoopFdi> fdi = factory.Make(s.control.u2_held_pct);
  const FdiRunSummary sum = RunFdiScenario(s, fdi.get(), options, nullptr, &observer);
  observer.Finish();
  // A run of class none is fault-free throughout: its alarm is its first false alarm.
  if (!r.day && r.fault == CampaignFault::kNone && !r.false_alarms.empty()) {
    r.alarm = r.false_alarms.front().alarm;
    r.alarm_s = r.false_alarms.front().t_s;
  }
  // Fault-free time: up to the onset, or the whole run.
  r.fault_free_h = (r.onset_s >= 0 ? r.onset_s : s.duration_s) / 3600.0;
  if (r.onset_s >= 0) {
    std::unique_ptr<LoopFdi> twin_fdi = factory.Make(s.control.u2_held_pct);
    r.noise_bound_s = ScenarioNoiseBound(s, observer.readings(), twin_fdi.get(), options,
                                         spec.noise_false_alarm_rate);
    const DisturbanceSpec& dist = spec.fault_runs.disturbance;
    r.identification_bound_s = ScenarioIdentificationBound(
        s, observer.valve_recorder(), dist.probability > 0 ? dist.inflow_cm3_s.hi : 0,
        spec.noise_false_alarm_rate);
  }
  r.reconfigured_s = sum.reconfigured_s;
  r.overflow = sum.overflowed;
  r.settle_s = sum.settled_s;
  r.iae_cm_s = sum.iae_h3_cm_s;
  return r;
}

std::vector<CampaignRecord> RunCampaign(const CampaignSpec& spec, const CampaignFdiFactory& factory,
                                        const CampaignRunOptions& o) {
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards) {
    throw Error("--shard", "needs 0 <= K < N, got " + std::to_string(o.shard) + "/" +
                               std::to_string(o.shards));
  }
  std::vector<std::uint64_t> indices;
  for (std::uint64_t i = static_cast<std::uint64_t>(o.shard);
       i < static_cast<std::uint64_t>(spec.scenario_count());
       i += static_cast<std::uint64_t>(o.shards)) {
    indices.push_back(i);
  }
  std::vector<CampaignRecord> records(indices.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards first_error, done and the progress call
  std::exception_ptr first_error;
  std::size_t first_error_at = indices.size();
  std::size_t done = 0;
  auto work = [&]() {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= indices.size() || failed.load()) return;
      try {
        const CampaignDraw d = DrawCampaignScenario(spec, indices[k]);
        records[k] = RunCampaignScenario(spec, d, factory);
      } catch (const Error& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (k < first_error_at) {
          first_error_at = k;
          first_error = std::make_exception_ptr(
              Error(spec.source + ": scenario " + std::to_string(indices[k]) + ": " + e.where(),
                    e.what_only()));
        }
        failed = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (o.progress != nullptr) o.progress(o.progress_context, done, indices.size());
    }
  };
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(indices.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return records;
}

}  // namespace anfis::validation
