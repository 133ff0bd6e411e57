// The campaign report (docs/campaign.md): from the records of a whole campaign (one run, or the
// merge of its shards) the figures per fault class and overall, the spec's criteria, and the
// same as Markdown, one self-contained HTML file with the plots inline, and JUnit XML.
//
// Per class (fault runs only; "none" runs count their whole time as fault-free):
//  - detection rate: runs with an alarm (any) at or after the onset; correct identification:
//    runs whose first such alarm names the true class (campaign_run.h); each with its 95 %
//    Wilson score interval;
//  - time to F_ACT, to identification (the candidate of eq. (23); valve faults) and to the alarm
//    (correctly identified runs), after the onset: median, p90, p95, p99 and max (nearest rank);
//  - DAMADICS indices: means over the runs (t_dt, t_it over the runs where they exist);
// the confusion matrix, true class (sensor faults by sensor) x first alarmed class, "none"
// included; false alarms per 1000 h of fault-free time (the days, the pre-onset time of fault
// runs, the whole of "none" runs) with a 95 % interval (Wilson over the fault-free hours as
// trials: at most one alarm per hour, so that a rare-event rate gets an interval), the days with
// an alarm; the worst cases (longest alarm delays per class, the closest calls of fault-free
// time). Everything is a pure function of the spec and the records: no time, host or shard.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "anfis/report/statistics.h"
#include "anfis/validation/campaign_results.h"
#include "anfis/validation/campaign_spec.h"

namespace anfis::validation {

struct ClassFigures {
  CampaignFault fault = CampaignFault::kNone;
  int runs = 0;
  int detected = 0;
  int identified = 0;
  Interval detection_ci{0, 1};
  Interval identification_ci{0, 1};
  std::vector<double> f_act_delays_s, identification_delays_s, alarm_delays_s;
  Distribution f_act, identification, alarm;
  double mean_t_dt_s = -1, mean_t_it_s = -1;
  double mean_r_fd = 0, mean_r_fi = 0, mean_r_td = 0, mean_r_ti = 0, mean_r_mi = 0;
  int overflows = 0;
  // Against the noise limit (noise_bound.h): the bound of the runs where it is reached, and the
  // alarm delay over the bound of the correctly identified ones.
  std::vector<double> noise_bounds_s, delay_over_bound;
  Distribution noise_bound, delay_ratio;
  // Against the disturbance limit (identification_bound.h): the bound of the valve-fault runs
  // where it is reached (the separable runs), how many of them are identified correctly (with a
  // 95 % Wilson interval), the alarm delay over the bound of those, and the runs identified
  // before the bound was reached (their alarm came before an ideal test could name the fault).
  std::vector<double> identification_bounds_s, delay_over_identification_bound;
  Distribution identification_bound, identification_delay_ratio;
  int separable = 0, separable_identified = 0, identified_before_bound = 0;
  Interval separable_identification_ci{0, 1};
};

// A row of the confusion matrix: the 4 valve faults, a sensor fault on L1-L3, none.
inline constexpr int kConfusionRows = 8;
const char* ConfusionRowName(int row);  // "stuck_at_minimum", ..., "sensor_L1", ..., "none"

struct CampaignFigures {
  std::string spec;         // as given in the results' header
  std::string description;  // the spec's
  std::string fdi_code;
  double noise_false_alarm_rate = 1e-7;  // the spec's, for the noise bound
  int fault_runs = 0, days = 0;
  std::vector<ClassFigures> classes;  // the classes that ran, in CampaignFault order
  ClassFigures overall;               // every fault run with a fault
  long long confusion[kConfusionRows][kCampaignAlarmCount] = {};
  double fault_free_h = 0;
  int false_alarms = 0;
  double false_alarms_per_1000h = 0;
  Interval false_alarms_per_1000h_ci{0, 0};
  int days_with_alarm = 0;
  Interval days_with_alarm_ci{0, 1};
  // Every fault-free alarm: scenario index, class, the alarm, its time; and the cumulated
  // fault-free hours at which it happened (records in index order).
  struct FaultFreeAlarm {
    std::uint64_t index;
    bool day;
    CampaignFault fault;
    FalseAlarm alarm;
    double at_cumulated_h;
  };
  std::vector<FaultFreeAlarm> fault_free_alarms;
  // Worst cases: scenario indices, worst first.
  struct Worst {
    std::uint64_t index;
    double value;
  };
  std::vector<std::vector<Worst>> longest_alarm_delays;  // per entry of `classes`, up to 3
  std::vector<Worst> closest_calls;  // closeness of fault-free time without alarm, up to 5
  // Correct identification by operating point: the h3 set point at t = 0 of the fault runs in
  // four equal bands of their range; per class (as `classes`) and band, identified and runs.
  double band_edges_cm[5] = {0, 0, 0, 0, 0};
  std::vector<std::array<int, 4>> band_identified, band_runs;
  // The median noise bound (s) per class and band (NaN where no run reaches one).
  std::vector<std::array<double, 4>> band_noise_bound;
  // Criteria of the spec: what is required (the JUnit testcase's name) and what was measured.
  struct Criterion {
    std::string name;      // "stuck_at_minimum: detection rate >= 77.0 %"
    std::string measured;  // "79.0 %"
    bool passed = false;
    std::string Line() const;  // "PASS stuck_at_minimum: detection rate >= 77.0 % (79.0 %)"
  };
  std::vector<Criterion> criteria;
  int failures = 0;

  bool passed() const { return failures == 0; }
};

CampaignFigures ComputeCampaignFigures(const CampaignSpec& spec, const CampaignResults& results);

std::string CampaignMarkdown(const CampaignFigures& f);
std::string CampaignJUnitXml(const CampaignFigures& f);
// The HTML report; the plots are rendered with gnuplot (SVG) in `scratch_dir` and inlined.
// Throws Error when gnuplot is missing or fails.
std::string CampaignHtml(const CampaignFigures& f, const std::string& scratch_dir);

}  // namespace anfis::validation
