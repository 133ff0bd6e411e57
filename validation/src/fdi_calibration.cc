#include "anfis/validation/fdi_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/control_design.h"
#include "anfis/plant/three_tank_model.h"

namespace anfis::validation {

namespace {

using runtime::ActuatorFault;
constexpr double kOff = 1e300;  // a threshold nothing reaches
const char* const kLetters[4] = {"A", "B", "C", "U"};

const std::vector<double>& Column(const Log& log, const std::string& name) {
  for (size_t c = 0; c < log.columns.size(); ++c) {
    if (log.columns[c] == name) return log.values[c];
  }
  throw Error("calibration trace", "no column " + name);
}

int MatchingModel(ActuatorFault f) {
  switch (f) {
    case ActuatorFault::kStuckAtMinimum:
    case ActuatorFault::kControllerFailure:
      return 0;  // A: CV1 delivers nothing
    case ActuatorFault::kStuckAtMaximum:
      return 1;
    case ActuatorFault::kStuckAtLastPosition:
      return 2;
    case ActuatorFault::kNone:
      break;
  }
  return 3;
}

ActuatorFault ParseFault(const JsonCursor& c) {
  const std::string name = c.Choice(
      {"stuck_at_minimum", "stuck_at_maximum", "stuck_at_last_position", "controller_failure"});
  for (ActuatorFault f : {ActuatorFault::kStuckAtMinimum, ActuatorFault::kStuckAtMaximum,
                          ActuatorFault::kStuckAtLastPosition, ActuatorFault::kControllerFailure}) {
    if (name == ActuatorFaultName(f)) return f;
  }
  return ActuatorFault::kNone;
}

plant::Scenario LoadAt(const JsonCursor& c) {
  try {
    return plant::LoadScenario(c.String());
  } catch (const Error& e) {
    throw Error(c.where() + ": " + e.where(), e.what_only());
  }
}

runtime::StateFeedbackConfig<double> Loop(const runtime::StateFeedbackGains<double>& g,
                                          const runtime::StateFeedbackConfig<double>& like) {
  runtime::StateFeedbackConfig<double> c = like;
  c.gains = g;
  return c;
}

// z with 2 (1 - Phi(z)) = p, i.e. erfc(z / sqrt(2)) = p, by bisection (p in (0, 1)).
double TwoSidedGaussianQuantile(double p) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (std::erfc(mid / std::sqrt(2.0)) > p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// The one-step noise model fitted to fault-free residual traces: every window deviation D_n
// (the runtime's own detector, unit scale) after skip_s, mean square per n, then least squares
// of ms(n) = noise^2 + n^2 drift^2 (drift^2 >= 0).
struct OneStepNoise {
  double noise_cm = 0, drift_cm = 0;
  std::vector<double> rms_cm;  // per n = 1 ... W
};
OneStepNoise FitOneStepNoise(const std::vector<const Log*>& traces,
                             const runtime::OneStepDetectorConfig<double>& like, double skip_s) {
  runtime::OneStepDetectorConfig<double> unit = like;
  unit.noise_cm = 1;
  unit.drift_cm = 0;
  const std::uint32_t w = unit.window_samples;
  std::vector<double> sum(w, 0.0);
  std::vector<double> count(w, 0.0);
  for (const Log* trace : traces) {
    const auto& t = Column(*trace, "t_s");
    const auto& r = Column(*trace, "one_step_residual_cm");
    runtime::OneStepDetector<double> d;
    d.Configure(unit);
    for (size_t k = 0; k < t.size(); ++k) {
      d.Step(r[k]);
      if (t[k] < skip_s || k < static_cast<size_t>(unit.bias_samples + w)) continue;
      for (std::uint32_t n = 1; n <= w; ++n) {
        sum[n - 1] += d.deviation(n) * d.deviation(n);
        count[n - 1] += 1;
      }
    }
  }
  OneStepNoise out;
  // Normal equations of ms(n) = a + b n^2.
  double s1 = 0, sx = 0, sxx = 0, sy = 0, sxy = 0;
  for (std::uint32_t n = 1; n <= w; ++n) {
    if (!(count[n - 1] > 0))
      throw Error("calibration", "the fault-free runs are too short for the one-step windows");
    const double ms = sum[n - 1] / count[n - 1];
    out.rms_cm.push_back(std::sqrt(ms));
    const double x = double(n) * double(n);
    s1 += 1;
    sx += x;
    sxx += x * x;
    sy += ms;
    sxy += x * ms;
  }
  double b = w > 1 ? (s1 * sxy - sx * sy) / (s1 * sxx - sx * sx) : 0.0;
  if (!(b > 0)) b = 0;
  double a = (sy - b * sx) / s1;
  if (!(a > 0)) {  // a fit through the noise floor: keep the one-sample window's mean square
    b = 0;
    a = sum[0] / count[0];
  }
  if (!(a > 0)) throw Error("calibration", "the one-step residual is 0 in every fault-free run");
  out.noise_cm = std::sqrt(a);
  out.drift_cm = std::sqrt(b);
  return out;
}

Log Run(const plant::Scenario& s, const FdiConfig& config, const CalibrationFdiFactory& factory,
        FdiRunSummary* summary) {
  auto fdi = factory.Make(config);
  Log trace;
  *summary = RunFdiScenario(s, fdi.get(), FdiRunOptions{}, &trace);
  return trace;
}

}  // namespace

FdiCalibrationSettings FdiCalibrationSettings::FromConfig(const FdiConfig& config) {
  const JsonCursor root =
      JsonCursor::Parse(config.calibration.dump(), config.source + ": /calibration");
  root.RequireObject();
  const JsonCursor c = root["settings"];
  c.RequireObject();
  c.RejectUnknownKeys({"fault_free", "perturbed", "faults", "design_set_point_cm",
                       "detection_margin", "sensor_margin", "mmo_margin", "mmo_window_s",
                       "mmo_window_c_s", "detection_false_alarm_probability"});
  FdiCalibrationSettings s;
  const JsonCursor ff = c["fault_free"];
  if (ff.Size() == 0) ff.Fail("needs at least one fault-free scenario");
  for (size_t i = 0; i < ff.Size(); ++i) {
    s.fault_free_paths.push_back(ff[i].String());
    s.fault_free.push_back(LoadAt(ff[i]));
  }
  if (c.Has("perturbed")) {
    const JsonCursor pt = c["perturbed"];
    for (size_t i = 0; i < pt.Size(); ++i) {
      s.perturbed_paths.push_back(pt[i].String());
      s.perturbed.push_back(LoadAt(pt[i]));
    }
  }
  const JsonCursor faults = c["faults"];
  if (faults.Size() == 0) faults.Fail("needs at least one fault scenario");
  for (size_t i = 0; i < faults.Size(); ++i) {
    const JsonCursor f = faults[i];
    f.RequireObject();
    f.RejectUnknownKeys({"scenario", "fault"});
    s.faults.push_back({f["scenario"].String(), LoadAt(f["scenario"]), ParseFault(f["fault"])});
  }
  s.design_set_point_cm = c.NumberOr("design_set_point_cm", s.design_set_point_cm);
  s.detection_margin = c.NumberOr("detection_margin", s.detection_margin);
  s.sensor_margin = c.NumberOr("sensor_margin", s.sensor_margin);
  s.mmo_margin = c.NumberOr("mmo_margin", s.mmo_margin);
  s.mmo_window_s = c.NumberOr("mmo_window_s", s.mmo_window_s);
  s.mmo_window_c_s = c.NumberOr("mmo_window_c_s", s.mmo_window_s);
  for (double m : {s.detection_margin, s.sensor_margin, s.mmo_margin}) {
    if (!(m >= 1)) c.Fail("margins must be >= 1");
  }
  if (!(s.mmo_window_s > 0)) c["mmo_window_s"].Fail("must be > 0");
  if (!(s.mmo_window_c_s > 0)) c["mmo_window_c_s"].Fail("must be > 0");
  if (c.Has("detection_false_alarm_probability")) {
    const JsonCursor a = c["detection_false_alarm_probability"];
    s.detection_false_alarm_probability = a.Number();
    if (!(s.detection_false_alarm_probability > 0 && s.detection_false_alarm_probability < 1)) {
      a.Fail("must be in (0, 1)");
    }
  }
  return s;
}

nlohmann::json FdiCalibrationSettings::ToJson() const {
  nlohmann::json j;
  j["fault_free"] = fault_free_paths;
  j["perturbed"] = perturbed_paths;
  nlohmann::json f = nlohmann::json::array();
  for (const auto& r : faults)
    f.push_back({{"scenario", r.scenario_path}, {"fault", ActuatorFaultName(r.fault)}});
  j["faults"] = f;
  j["design_set_point_cm"] = design_set_point_cm;
  j["detection_margin"] = detection_margin;
  j["sensor_margin"] = sensor_margin;
  j["mmo_margin"] = mmo_margin;
  j["mmo_window_s"] = mmo_window_s;
  j["mmo_window_c_s"] = mmo_window_c_s;
  j["detection_false_alarm_probability"] = detection_false_alarm_probability;
  return j;
}

std::string FdiCalibrationSummary::BriefReport() const {
  const auto& p = config.params;
  std::string s = "detection threshold " + FormatSignificant(p.actuator.eta_a_threshold, 6) +
                  "; MMO thresholds (A/B/C/U, cm): ";
  for (int m = 0; m < 3; ++m) {
    const auto& g = p.mmo_thresholds[m];
    s += std::string(m ? ", " : "") + FormatFixedPrintf(g.gamma_a, 3) + "/" +
         FormatFixedPrintf(g.gamma_b, 3) + "/" + FormatFixedPrintf(g.gamma_c, 3) + "/" +
         FormatFixedPrintf(g.gamma_u, 3);
  }
  return s;
}

FdiCalibrationSummary CalibrateFdi(const FdiConfig& start, const FdiCalibrationSettings& s,
                                   const CalibrationFdiFactory& factory) {
  FdiConfig config = start;
  runtime::FdiParameters<double>& p = config.params;
  nlohmann::json measured;

  // 1. Gains at the design set point (docs/control.md).
  const plant::PlantParameters& plant = s.fault_free.front().plant;
  const plant::OperatingPoint op1 =
      plant::SolveOperatingPointForH3(plant, s.design_set_point_cm, p.u2_held_pct);
  plant::ControlDesignOptions o1;
  o1.input = plant::ControlInput::kU1;
  o1.sample_time_s = config.sample_time_s;
  p.u1_control = Loop(plant::DesignStateFeedback(plant, op1, o1), p.u1_control);
  const plant::OperatingPoint op2 =
      plant::SolveOperatingPointForH3WithU2(plant, s.design_set_point_cm, 0.0);
  plant::ControlDesignOptions o2;
  o2.input = plant::ControlInput::kU2;
  o2.sample_time_s = config.sample_time_s;
  p.u2_control = Loop(plant::DesignStateFeedback(plant, op2, o2), p.u2_control);

  // 2. Fault-free maxima with every alarm off.
  FdiConfig quiet = config;
  quiet.params.actuator.eta_a_threshold = kOff;
  quiet.params.live_zero_enabled = false;
  for (auto& row : quiet.params.sensor_alarms.threshold) {
    for (double& v : row) v = kOff;
  }
  const double skip_s = std::max(static_cast<double>(p.actuator.hold_off),
                                 static_cast<double>(p.sensor_alarms.hold_off)) *
                        config.sample_time_s;
  double max_detection = 0;
  double max_eta[3][3] = {};
  std::vector<const plant::Scenario*> all_quiet;
  for (const plant::Scenario& sc : s.fault_free) all_quiet.push_back(&sc);
  for (const plant::Scenario& sc : s.perturbed) all_quiet.push_back(&sc);
  std::vector<Log> quiet_traces(all_quiet.size());
  for (size_t r = 0; r < all_quiet.size(); ++r) {
    FdiRunSummary sum;
    quiet_traces[r] = Run(*all_quiet[r], quiet, factory, &sum);
    const Log& trace = quiet_traces[r];
    const auto& t = Column(trace, "t_s");
    const auto& d = Column(trace, "detection");
    // F_ACT may rise in a perturbed run (the MMOs reject it); a sensor alarm may not.
    for (size_t k = 0; k < t.size() && r < s.fault_free.size(); ++k) {
      if (t[k] >= skip_s) max_detection = std::max(max_detection, d[k]);
    }
    for (int i = 0; i < 3; ++i) {
      for (int m = 0; m < 3; ++m) {
        const auto& e = Column(trace, "eta_" + std::to_string(m + 1) + std::to_string(i + 1));
        for (size_t k = 0; k < t.size(); ++k) {
          if (t[k] >= skip_s) max_eta[i][m] = std::max(max_eta[i][m], e[k]);
        }
      }
    }
  }
  // The one-step noise model from the fault-free runs; with the one-step detection, the largest
  // z they give under it (the runtime's detector on their residuals) and the threshold z_a.
  // The residual is computed only by a one-step form, so the fault-free runs are repeated with
  // the one-step detection (every alarm still off) unless it is the configured one.
  std::vector<Log> residual_traces;
  std::vector<const Log*> fault_free_traces;
  if (p.detection == runtime::DetectionFunction::kOneStep) {
    for (size_t r = 0; r < s.fault_free.size(); ++r) fault_free_traces.push_back(&quiet_traces[r]);
  } else {
    FdiConfig one_step_quiet = quiet;
    one_step_quiet.params.detection = runtime::DetectionFunction::kOneStep;
    for (const plant::Scenario& sc : s.fault_free) {
      FdiRunSummary sum;
      residual_traces.push_back(Run(sc, one_step_quiet, factory, &sum));
    }
    for (const Log& t : residual_traces) fault_free_traces.push_back(&t);
  }
  const OneStepNoise noise = FitOneStepNoise(fault_free_traces, p.one_step, skip_s);
  p.one_step.noise_cm = noise.noise_cm;
  p.one_step.drift_cm = noise.drift_cm;
  const bool one_step = p.detection == runtime::DetectionFunction::kOneStep;
  if (one_step) {
    max_detection = 0;
    for (const Log* trace : fault_free_traces) {
      const auto& t = Column(*trace, "t_s");
      const auto& r = Column(*trace, "one_step_residual_cm");
      runtime::OneStepDetector<double> d;
      d.Configure(p.one_step);
      for (size_t k = 0; k < t.size(); ++k) {
        const double z = d.Step(r[k]);
        if (t[k] >= skip_s) max_detection = std::max(max_detection, z);
      }
    }
  }
  if (!(max_detection > 0))
    throw Error("calibration", "the detection function is 0 in every fault-free run");
  p.actuator.eta_a_threshold = one_step
                                   ? TwoSidedGaussianQuantile(s.detection_false_alarm_probability)
                                   : s.detection_margin * max_detection;
  nlohmann::json eta = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    for (int m = 0; m < 3; ++m) {
      p.sensor_alarms.threshold[i][m] =
          std::max(s.sensor_margin * s.sensor_margin * max_eta[i][m], 1e-6);
    }
    eta.push_back({max_eta[i][0], max_eta[i][1], max_eta[i][2]});
  }
  measured["fault_free_max_detection"] = max_detection;
  measured["one_step_rms_cm"] = noise.rms_cm;
  measured["fault_free_max_sensor_eta"] = eta;

  // 3. MMO errors after F_ACT: the matching model in the fault runs, U in the fault-free runs.
  FdiConfig probe = config;
  for (auto& g : probe.params.mmo_thresholds) g = {kOff, kOff, kOff, kOff};  // no alarm
  probe.params.mmo_separation_cm = 0;  // nor identification by separation
  double match[3][4] = {};
  bool seen[3][4] = {};
  nlohmann::json fault_runs = nlohmann::json::array();
  auto window_max = [&](const Log& trace, double from_s, int i, int model) {
    const auto& t = Column(trace, "t_s");
    const auto& f = Column(trace, "mmo" + std::to_string(i + 1) + "_f_" + kLetters[model]);
    double m = 0;
    for (size_t k = 0; k < t.size(); ++k) {
      const double window = model == runtime::kMmoModelC ? s.mmo_window_c_s : s.mmo_window_s;
      if (t[k] >= from_s && t[k] <= from_s + window) m = std::max(m, f[k]);
    }
    return m;
  };
  for (const CalibrationFaultRun& r : s.faults) {
    FdiRunSummary sum;
    const Log trace = Run(r.scenario, probe, factory, &sum);
    if (sum.detection_s < 0) {
      throw Error("calibration: " + r.scenario_path,
                  "F_ACT never set with the calibrated detection threshold");
    }
    const int model = MatchingModel(r.fault);
    nlohmann::json run = {{"scenario", r.scenario_path}, {"f_act_s", sum.detection_s}};
    nlohmann::json maxima = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) {
      const double m = window_max(trace, sum.detection_s, i, model);
      match[i][model] = std::max(match[i][model], m);
      seen[i][model] = true;
      maxima.push_back(m);
    }
    run["matching_model"] = kLetters[model];
    run["max_matching_error_cm"] = maxima;
    fault_runs.push_back(run);
  }
  // U is the dedicated observer replayed with the actual inputs, so its error function over a
  // window starting at t0 is |e(t) - e(t0)| with e = x - x_hat of the dedicated observer itself:
  // measured on the fault-free traces at every start t0 after the hold-off.
  const char* const kLevel[3] = {"h1_cm", "h2_cm", "h3_cm"};
  for (const plant::Scenario& sc : s.fault_free) {
    FdiRunSummary sum;
    const Log trace = Run(sc, quiet, factory, &sum);
    const auto& t = Column(trace, "t_s");
    for (int i = 0; i < 3; ++i) {
      const size_t slot = p.mmo_observer[i];
      const auto& x = Column(trace, kLevel[runtime::ObserverSlotState(slot)]);
      const auto& xh = Column(trace, FdiObserverNames()[slot] + "_cm");
      const size_t w = static_cast<size_t>(std::llround(s.mmo_window_s / config.sample_time_s));
      for (size_t k0 = 0; k0 < t.size(); ++k0) {
        if (t[k0] < skip_s) continue;
        const double e0 = x[k0] - xh[k0];
        for (size_t k = k0; k < t.size() && k <= k0 + w; ++k) {
          match[i][3] = std::max(match[i][3], std::fabs(x[k] - xh[k] - e0));
        }
      }
      seen[i][3] = true;
    }
  }
  nlohmann::json gammas = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    double g[4];
    double largest = 0;
    for (int m = 0; m < 3; ++m) {
      if (!seen[i][m]) {
        throw Error("calibration", std::string("no fault run in which model ") + kLetters[m] +
                                       " matches: add one to /calibration/settings/faults");
      }
      g[m] = std::max(s.mmo_margin * match[i][m], 0.05);
      largest = std::max(largest, g[m]);
    }
    g[3] = seen[i][3] ? std::max(s.mmo_margin * match[i][3], 0.05) : largest;
    p.mmo_thresholds[i] = {g[0], g[1], g[2], g[3]};
    gammas.push_back({match[i][0], match[i][1], match[i][2], match[i][3]});
  }
  measured["fault_runs"] = fault_runs;
  measured["max_matching_mmo_error_cm"] = gammas;

  nlohmann::json cal = nlohmann::json::object();
  cal["settings"] = s.ToJson();
  cal["measured"] = measured;
  cal["rule"] =
      "anfis calibrate (validation/fdi_calibration.h): gains by pole placement at the design set "
      "point; one-step noise and drift fitted to the fault-free window deviations; detection "
      "threshold = the Gaussian quantile of detection_false_alarm_probability (one-step "
      "detection) or detection_margin x fault-free maximum; sensor thresholds = "
      "sensor_margin^2 x fault-free maxima; Gamma = mmo_margin x the largest error of the "
      "matching model within mmo_window_s (C: mmo_window_c_s) of F_ACT";
  config.calibration = cal;
  FdiCalibrationSummary out;
  out.config = config;
  out.figures = measured;
  return out;
}

}  // namespace anfis::validation
