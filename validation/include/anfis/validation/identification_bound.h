// The identification delay a tank-1 disturbance of the rig's size allows (issue 15: "correct
// identification of the faults that are detectable by the stated condition"; docs/campaign.md,
// "The disturbance limit"). The noise bound (noise_bound.h) says when a fault is seen at all; a
// stuck valve must also be told from a drain or an inflow into tank 1, which changes the same
// flow: a valve stuck at maximum while the command is u1 feeds tank 1 exactly like a healthy valve
// plus an inflow of k1 (100 - u1). Until the fault's departure from the healthy path is larger, or
// shaped otherwise, than any disturbance the rig can have, no test on the levels can name the
// valve without naming the disturbance too; this bound is the earliest time an ideal test can.
//
// The ideal test knows the plant, the change time and the healthy path exactly. The fault's
// departure is P(m) = y1(t_on + m) - y1'(t_on + m) - (y1(t_on) - y1'(t_on)), m = 1, 2, ..., t_on
// the first CV1 fault, the reading of L1 in the faulty run less that of its shadow: the same
// scenario without its CV1 faults (a sensor fault stays, and cancels), the same noise seed, run
// open loop with the faulty run's valve commands (so the healthy valve follows, with its lag,
// exactly the commands the loop gave under the fault; the noise cancels, the ADC step does not). A
// disturbance is a constant flow change from t_on whose level rate is at most d_max (cm per
// sample): P_d(m) = d m, |d| <= d_max, which includes d = 0 (no fault). The readings carry white
// noise of sigma = ReadingSigmaCm(s, L1). After n samples the distance of the fault from the
// closest disturbance, in units of the noise, is
//
//   delta(n)^2 = min_{|d| <= d_max} sum_{m=1}^{n} (P(m) - d m)^2 / sigma^2,
//
// and a test that keeps the false-alarm probability alpha against every such disturbance, and
// names the fault half the time, needs delta(n) >= z = Phi^-1(1 - alpha) (the same convention as
// the noise bound, which is this test for one sample against d = 0 only). The bound is
//
//   t_ident = min { n ts : delta(n) >= z },
//
// taken up to the faulty run's first actuator alarm (after it the reconfiguration, not the fault,
// moves the levels; a run alarmed earlier has no bound: its FDI named the fault sooner than an
// ideal test keeping alpha could), -1 when not reached. d_max is the largest tank-1 disturbance the
// rig can see at the level of the onset: its drain V5, beta5 a5 sqrt(2 g h1), or the largest inflow
// stated, whichever is larger, over A1. Only tank 1 is tested: a disturbance of tank 1 moves h2
// and h3 exactly as the fault does, so L2 and L3 add nothing that tells them apart. A controller
// failure is seen by the loop current at the onset (one sample, as the noise bound); sensor
// faults and fault-free runs have none (-1). Units: s, cm, cm^3/s.
#pragma once

#include <array>
#include <vector>

#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/scenario.h"
#include "anfis/validation/noise_bound.h"

namespace anfis::validation {

// d_max (cm per sample): the larger of tank 1's drain flow at level h1_cm and inflow_max_cm3_s,
// over A1, times the sample time ts.
double LargestTank1DisturbanceCm(const plant::PlantParameters& p, double h1_cm,
                                 double inflow_max_cm3_s, double ts);

// The first n (in samples, from 1) with delta(n) >= z for the departure P(1), P(2), ... (cm),
// sigma > 0 (cm), d_max >= 0 (cm per sample); -1 when not reached within the departure given.
long long DisturbanceSeparatedSamples(const std::vector<double>& departure_cm, double sigma_cm,
                                      double d_max_cm, double z);

// The time of the scenario's first CV1 fault other than "none", -1 when it has none.
double FirstValveFaultOnset(const plant::Scenario& s);

// Records what the bound needs of a run with the fault: the L1 readings from onset_s on and the
// valve commands (u1, u2) of every sample from the start, both up to the first actuator alarm
// included; nothing when onset_s < 0.
class ValveFaultRecorder : public FdiSampleObserver {
 public:
  ValveFaultRecorder(double onset_s, double ts) : onset_(onset_s), ts_(ts) {}
  void OnSample(double t_s, const runtime::FdiInput<double>& in,
                const runtime::FdiOutput<double>& out) override;
  const std::vector<double>& l1_readings() const { return l1_; }
  const std::vector<std::array<double, 2>>& commands() const { return commands_; }

 private:
  double onset_, ts_;
  bool alarm_up_ = false;
  std::vector<double> l1_;
  std::vector<std::array<double, 2>> commands_;
};

// The bound of scenario `s` (above) whose run with the fault gave `faulty` (a ValveFaultRecorder
// from FirstValveFaultOnset(s)); inflow_max_cm3_s is the largest inflow disturbance the
// conditions can put into tank 1 (0: none beyond the drain).
double ScenarioIdentificationBound(const plant::Scenario& s, const ValveFaultRecorder& faulty,
                                   double inflow_max_cm3_s, double alpha = 1e-7);

}  // namespace anfis::validation
