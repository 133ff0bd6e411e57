// Worst-case search over a campaign's scenario parameters (after Varga et al., verification of
// actuator-jam detection: Monte Carlo first, then global optimisation over the scenario
// parameters for the conditions that delay detection most or raise a false alarm).
//
// For each fault class of the spec and for the fault-free case, the search keeps the discrete
// choices of a start draw (which sensor, step signs, drain or inflow, which tank, noise seed) and
// moves its continuous values (CampaignDraw::GetContinuous: onset, operating point, step times
// and sizes, disturbance timing, length and size, fault size, noise, lags, plant mismatch) inside
// the spec's ranges, scaled to [0, 1]: NLopt's DIRECT-L (global, deterministic) for
// global_evaluations, then COBYLA (local) from the best point for local_evaluations. Each start
// draw gets its share of the budget; the best over the starts is kept.
//  - fault classes: maximise the alarm delay after the onset; a run that does not identify the
//    fault scores after_onset_s + 1 ("missed", the worst);
//  - fault-free (a run of the draw without its fault, i.e. class none): maximise the closeness
//    of campaign_run.h (max of the actuator and sensor figures, 2 = an alarm fired).
// Deterministic: the same spec, FDI and options give the same worst cases.
#pragma once

#include <string>
#include <vector>

#include "anfis/plant/scenario.h"
#include "anfis/validation/campaign_run.h"
#include "anfis/validation/campaign_spec.h"

namespace anfis::validation {

struct WorstCaseOptions {
  int starts = 2;               // start draws per class (its first draws in the campaign)
  int global_evaluations = 60;  // per start
  int local_evaluations = 20;   // per start
  int jobs = 1;                 // classes searched in parallel
  void (*progress)(void* context, const std::string& line) = nullptr;  // one line per class
  void* progress_context = nullptr;

  bool IsValid(std::string* error) const;
};

struct WorstCase {
  std::string target;  // the class name, or "fault_free"
  CampaignDraw draw;   // the worst draw found
  plant::Scenario scenario;
  CampaignRecord record;
  double figure = 0;         // alarm delay (s), or the closeness
  bool missed = false;       // a fault that was not identified
  bool false_alarm = false;  // fault-free: an alarm fired
  double start_figure = 0;   // the best start draw's figure before the search
  int evaluations = 0;
  std::string Brief() const;
};

// One WorstCase per fault class of the spec (in CampaignFault order), then "fault_free". Throws
// Error when the spec has no fault runs or the options are invalid.
std::vector<WorstCase> SearchWorstCases(const CampaignSpec& spec, const CampaignFdiFactory& factory,
                                        const WorstCaseOptions& options);

}  // namespace anfis::validation
