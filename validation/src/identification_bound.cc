#include "anfis/validation/identification_bound.h"

#include <algorithm>
#include <cmath>

#include "anfis/core/util/error.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::validation {

namespace {

// Gives the recorded valve commands back sample by sample (the last one held after them): the
// shadow run of a scenario is open loop along the commands of its faulty run.
class CommandReplay : public LoopFdi {
 public:
  CommandReplay(const std::vector<std::array<double, 2>>* commands, double u2_held_pct)
      : commands_(commands), u2_held_(u2_held_pct) {}
  bool Init(const double*, double, double) override { return !commands_->empty(); }
  runtime::FdiOutput<double> Step(const runtime::FdiInput<double>&) override {
    runtime::FdiOutput<double> out{};
    out.failed_sensor = -1;
    const std::array<double, 2>& c = (*commands_)[std::min(next_, commands_->size() - 1)];
    ++next_;
    out.u1_cmd_pct = c[0];
    out.u2_cmd_pct = c[1];
    return out;
  }
  double u2_held_pct() const override { return u2_held_; }

 private:
  const std::vector<std::array<double, 2>>* commands_;
  double u2_held_;
  std::size_t next_ = 0;
};

}  // namespace

double LargestTank1DisturbanceCm(const plant::PlantParameters& p, double h1_cm,
                                 double inflow_max_cm3_s, double ts) {
  const double drain = plant::OrificeFlow(p.drain_ratio[0] * p.drain_area_cm2[0], p.gravity_cm_s2,
                                          std::max(0.0, h1_cm));
  return std::max(drain, std::max(0.0, inflow_max_cm3_s)) / p.tank_area_cm2[0] * ts;
}

long long DisturbanceSeparatedSamples(const std::vector<double>& departure_cm, double sigma_cm,
                                      double d_max_cm, double z) {
  if (!(sigma_cm > 0) || !(d_max_cm >= 0) || !std::isfinite(z)) {
    throw Error("identification bound", "needs sigma > 0, d_max >= 0 and a finite z");
  }
  // Sums over m = 1 ... n of P^2, m P and m^2: the best d is the clamped least-squares slope.
  double spp = 0, smp = 0, smm = 0;
  const double need = z * z * sigma_cm * sigma_cm;
  for (std::size_t k = 0; k < departure_cm.size(); ++k) {
    const double m = static_cast<double>(k + 1), pm = departure_cm[k];
    spp += pm * pm;
    smp += m * pm;
    smm += m * m;
    const double d = std::clamp(smp / smm, -d_max_cm, d_max_cm);
    const double sse = spp - 2 * d * smp + d * d * smm;
    if (sse >= need) return static_cast<long long>(k + 1);
  }
  return -1;
}

double FirstValveFaultOnset(const plant::Scenario& s) {
  for (const plant::ScenarioEvent& e : s.events) {
    if (e.type == plant::EventType::kValveFault && e.valve_fault != plant::ValveFault::kNone) {
      return e.t_s;
    }
  }
  return -1;
}

void ValveFaultRecorder::OnSample(double t_s, const runtime::FdiInput<double>& in,
                                  const runtime::FdiOutput<double>& out) {
  if (onset_ < 0 || alarm_up_) return;
  commands_.push_back({out.u1_cmd_pct, out.u2_cmd_pct});
  if (t_s >= onset_ - 1e-9 * ts_) l1_.push_back(in.h_cm[0]);
  alarm_up_ = out.alarm != runtime::ActuatorFault::kNone;
}

double ScenarioIdentificationBound(const plant::Scenario& s, const ValveFaultRecorder& faulty,
                                   double inflow_max_cm3_s, double alpha) {
  const double onset = FirstValveFaultOnset(s);
  if (onset < 0) return -1;
  if (ControllerFailureAt(s, onset)) return s.sim.sample_time_s;
  if (faulty.l1_readings().size() < 2 || faulty.commands().empty()) return -1;
  const plant::Scenario shadow = WithoutValveFaults(s);
  CommandReplay replay(&faulty.commands(), shadow.control.u2_held_pct);
  ValveFaultRecorder shadow_readings(onset, shadow.sim.sample_time_s);
  FdiRunOptions o;
  o.keep_trace = false;
  RunFdiScenario(shadow, &replay, o, nullptr, &shadow_readings);
  const std::vector<double>& yf = faulty.l1_readings();
  const std::vector<double>& ys = shadow_readings.l1_readings();
  const std::size_t n = std::min(yf.size(), ys.size());
  if (n < 2) return -1;
  std::vector<double> departure;
  departure.reserve(n - 1);
  const double start = yf[0] - ys[0];
  for (std::size_t k = 1; k < n; ++k) departure.push_back(yf[k] - ys[k] - start);
  const double ts = s.sim.sample_time_s;
  const double d_max = LargestTank1DisturbanceCm(s.plant, yf[0], inflow_max_cm3_s, ts);
  const long long samples =
      DisturbanceSeparatedSamples(departure, ReadingSigmaCm(s, 0), d_max, OneSidedQuantile(alpha));
  return samples < 0 ? -1 : static_cast<double>(samples) * ts;
}

}  // namespace anfis::validation
