// Running campaign scenarios (campaign_scenario.h) with an FDI in the loop (fdi_loop.h) and what
// each run gives: the CampaignRecord, one JSON line of the results file (campaign_results.h).
//
// Per run, times absolute in s (-1: did not happen), "after the onset" meaning t >= onset:
//  - f_act_s: first sample at or after the onset with F_ACT up;
//  - identified_s: first sample at or after the onset whose candidate is the true CV1 fault
//    (valve faults only);
//  - alarm / alarm_s: the first alarm at or after the onset, actuator (its kind) or sensor
//    ("sensor_L<k>"), whichever comes first; "none" when none (a run of class none, fault-free
//    throughout: its first false alarm);
//  - pre-onset (the whole run for class "none" and for days): the alarms raised (each is a false
//    alarm), the F_ACT rises, the fault-free hours;
//  - the DAMADICS indices (Bartys et al. 2006) with F_ACT as the detection signal and the alarm
//    naming the true class as the isolation signal: t_dt, t_it (to the LAST rising edge after the
//    onset, s after the onset), r_fd, r_fi (fraction of the pre-onset time with the signal up),
//    r_td, r_ti (fraction of the post-onset time), r_mi (fraction of the post-onset time with an
//    alarm naming another class up);
//  - closeness: how near the fault-free time came to an alarm (the worst-case search's figure),
//    actuator = min(1, max detection / threshold) + longest candidate streak / confirmation
//    persistence, sensor = min(1, max over samples and sensors of the smallest ratio of the
//    three decision functions pointing at that sensor to their thresholds) + longest streak of
//    such a sensor pattern / sensor persistence. Each is in [0, 2]; 2 means the alarm fired.
//  - reconfiguration, overflow, settle time and IAE of h3 (FdiRunSummary);
//  - noise_bound_s: the detection delay the sensor noise allows (noise_bound.h), from a second
//    run of the scenario without its fault; identification_bound_s: the delay a tank-1
//    disturbance of the rig's size allows for naming a valve fault (identification_bound.h), from
//    a third run without the fault, open loop along the faulty run's commands.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "anfis/runtime/fdi_system.h"
#include "anfis/validation/campaign_scenario.h"
#include "anfis/validation/campaign_spec.h"
#include "anfis/validation/fdi_loop.h"

namespace anfis::validation {

// What a campaign alarm names: an actuator fault, a sensor, or nothing.
enum class CampaignAlarm {
  kNone,
  kStuckAtMinimum,
  kStuckAtMaximum,
  kStuckAtLastPosition,
  kControllerFailure,
  kSensor1,
  kSensor2,
  kSensor3,
};
inline constexpr int kCampaignAlarmCount = 8;
const char* CampaignAlarmName(CampaignAlarm a);             // "none", ..., "sensor_L1"
CampaignAlarm ParseCampaignAlarm(const std::string& name);  // throws Error
// The alarm that identifies the true class of a run (kNone for kNone).
CampaignAlarm ExpectedCampaignAlarm(CampaignFault fault, int sensor);

struct FalseAlarm {
  CampaignAlarm alarm = CampaignAlarm::kNone;
  double t_s = 0;
};

struct CampaignRecord {
  std::uint64_t index = 0;
  bool day = false;
  std::uint64_t day_seed = 0;
  CampaignFault fault = CampaignFault::kNone;
  int sensor = -1;
  double onset_s = -1;  // -1 for days
  double duration_s = 0;
  double h3_cm = 0;
  double f_act_s = -1;
  double identified_s = -1;
  CampaignAlarm alarm = CampaignAlarm::kNone;
  double alarm_s = -1;
  double reconfigured_s = -1;
  bool overflow = false;
  double settle_s = -1;
  double iae_cm_s = 0;
  // Fault-free time.
  double fault_free_h = 0;
  std::vector<FalseAlarm> false_alarms;
  int f_act_rises_fault_free = 0;
  // DAMADICS indices (-1 where undefined: no onset, or no rising edge).
  double t_dt_s = -1, t_it_s = -1;
  double r_fd = 0, r_fi = 0, r_td = 0, r_ti = 0, r_mi = 0;
  double actuator_closeness = 0;
  double sensor_closeness = 0;
  // The delay the sensor noise allows (noise_bound.h), s after the onset; -1: not reached before
  // the first alarm, or no fault.
  double noise_bound_s = -1;
  // The delay a tank-1 disturbance allows for naming a valve fault (identification_bound.h), s
  // after the onset; -1: not reached before the first alarm, or no valve fault.
  double identification_bound_s = -1;

  bool detected() const { return alarm != CampaignAlarm::kNone; }
  bool identified() const {
    return alarm != CampaignAlarm::kNone && alarm == ExpectedCampaignAlarm(fault, sensor);
  }
};

// A fresh FDI for one campaign run, holding u2 at the run's value. Make() must be callable from
// several threads at once.
class CampaignFdiFactory {
 public:
  virtual ~CampaignFdiFactory() = default;
  virtual std::unique_ptr<LoopFdi> Make(double u2_held_pct) const = 0;
  // The FDI's parameters in double (the closeness figures' thresholds).
  virtual const runtime::FdiParameters<double>& params() const = 0;
};

// Runs scenario `draw` of `spec` once (with the eq. (24) reconfiguration as configured).
CampaignRecord RunCampaignScenario(const CampaignSpec& spec, const CampaignDraw& draw,
                                   const CampaignFdiFactory& factory);

struct CampaignRunOptions {
  int shard = 0;  // run the scenarios i with i mod shards == shard
  int shards = 1;
  int jobs = 1;  // worker threads (the results do not depend on it)
  // Called after each finished scenario, under a lock (never concurrently), from a worker.
  void (*progress)(void* context, std::size_t done, std::size_t total) = nullptr;
  void* progress_context = nullptr;
};

// Every scenario of the shard, in index order. Throws the first error of any run (with the
// scenario index in its where()).
std::vector<CampaignRecord> RunCampaign(const CampaignSpec& spec, const CampaignFdiFactory& factory,
                                        const CampaignRunOptions& options);

}  // namespace anfis::validation
