// The detection delay the sensor noise allows (issue 15, "What the limit is"): how soon after its
// onset a fault can be detected at all by a test on the level readings that keeps a stated false
// alarm rate, whatever the models. A campaign reports every alarm delay as a ratio to it.
//
// The fault's signature is the difference of the readings of two runs of one scenario, with the
// fault and without it (its twin: the same draw, the same noise seed, so the noise draws are the
// same and cancel; the ADC step does not), d_i(t) = y_i(t) - y'_i(t) for the sensors L1-L3. A
// one-sided test of one sample against white Gaussian noise of standard deviation
// sigma_i = sqrt(noise_std_cm^2 + q_i^2 / 12) (q_i the ADC step when quantised) with a false-alarm
// probability alpha per sample needs |d_i| >= z sigma_i, z = Phi^-1(1 - alpha) (alpha = 1e-7:
// z = 5.199). The bound is the first sample t >= onset at which some sensor's signature reaches
// it, minus the onset:
//
//   t_bound = min { t - t_on : t >= t_on, max_i |d_i(t)| / (z sigma_i) >= 1 }.
//
// The readings are taken up to the faulty run's first alarm (after it the reconfiguration, not the
// fault, moves the levels); -1 when the signature stays below the threshold until then or until
// the end. A controller failure is seen by the 4-20 mA loop current, which falls to 0 mA at the
// onset with no noise: its bound is one sample. Units: s, cm.
#pragma once

#include <array>
#include <vector>

#include "anfis/plant/scenario.h"
#include "anfis/validation/fdi_loop.h"

namespace anfis::validation {

// z with P(N(0, 1) > z) = alpha, alpha in (0, 0.5]; throws Error outside.
double OneSidedQuantile(double alpha);

// sigma_i of sensor i of the scenario (noise and ADC step, see above).
double ReadingSigmaCm(const plant::Scenario& s, int sensor);

// The bound from the readings of the faulty run and of its twin, sample by sample from the onset
// (equal lengths, or the shorter is used), with sample time ts. -1: not reached.
double NoiseLimitedDelay(const plant::Scenario& s, const std::vector<std::array<double, 3>>& faulty,
                         const std::vector<std::array<double, 3>>& twin, double alpha);

// The time of the scenario's first fault event (a CV1 fault other than "none", or a sensor
// fault), -1 when it has none; and the scenario without its fault events (the twin).
double FirstFaultOnset(const plant::Scenario& s);
plant::Scenario WithoutFaults(const plant::Scenario& s);
// The scenario without its CV1 fault events (its sensor faults kept), and whether a controller
// failure starts at t_s (its bound is one sample: the loop current falls to 0 mA at once).
plant::Scenario WithoutValveFaults(const plant::Scenario& s);
bool ControllerFailureAt(const plant::Scenario& s, double t_s);

// Records a run's readings L1-L3 from onset_s on, up to its first alarm (actuator or sensor)
// included: the faulty run's and its twin's, for NoiseLimitedDelay.
class ReadingsRecorder : public FdiSampleObserver {
 public:
  ReadingsRecorder(double onset_s, double ts) : onset_(onset_s), ts_(ts) {}
  void OnSample(double t_s, const runtime::FdiInput<double>& in,
                const runtime::FdiOutput<double>& out) override;
  const std::vector<std::array<double, 3>>& readings() const { return readings_; }

 private:
  double onset_, ts_;
  bool alarm_up_ = false;
  std::vector<std::array<double, 3>> readings_;
};

// The bound of scenario `s` whose run with the fault gave `faulty` (a ReadingsRecorder's from
// FirstFaultOnset(s)): its twin WithoutFaults(s) runs with `twin_fdi` in the loop. A controller
// failure's bound is one sample; -1 without a fault or when the bound is not reached.
double ScenarioNoiseBound(const plant::Scenario& s,
                          const std::vector<std::array<double, 3>>& faulty, LoopFdi* twin_fdi,
                          const FdiRunOptions& options, double alpha = 1e-7);

}  // namespace anfis::validation
