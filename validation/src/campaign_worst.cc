#include "anfis/validation/campaign_worst.h"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>

#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"

namespace anfis::validation {

namespace {

struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

// One search target: a class (fault runs of that class) or the fault-free case.
struct Target {
  std::string name;
  bool fault_free = false;
  CampaignFault fault = CampaignFault::kNone;
};

class Search {
 public:
  Search(const CampaignSpec& spec, const CampaignFdiFactory& factory, const Target& target,
         const CampaignDraw& start)
      : spec_(spec), factory_(factory), target_(target), base_(start) {
    cont_ = base_.GetContinuous(spec_);
  }

  // The figure of the draw at scaled point z (each coordinate in [0, 1]); remembers the best.
  double Evaluate(const std::vector<double>& z) {
    CampaignDraw d = base_;
    std::vector<double> x(z.size());
    for (std::size_t k = 0; k < z.size(); ++k) {
      x[k] = cont_.lo[k] + std::min(1.0, std::max(0.0, z[k])) * (cont_.hi[k] - cont_.lo[k]);
    }
    if (!x.empty()) d.SetContinuous(spec_, x);
    const CampaignRecord r = RunCampaignScenario(spec_, d, factory_);
    const double figure = Figure(r);
    ++evaluations_;
    if (evaluations_ == 1 || figure > best_figure_) {
      best_figure_ = figure;
      best_draw_ = d;
      best_record_ = r;
    }
    return figure;
  }

  double Figure(const CampaignRecord& r) const {
    if (target_.fault_free) return std::max(r.actuator_closeness, r.sensor_closeness);
    if (!r.identified()) return spec_.fault_runs.after_onset_s + 1;
    return r.alarm_s - r.onset_s;
  }

  // DIRECT-L then COBYLA; returns the best figure.
  double Run(int global_evaluations, int local_evaluations) {
    const unsigned n = static_cast<unsigned>(cont_.x.size());
    std::vector<double> z(n);
    for (unsigned k = 0; k < n; ++k) {
      z[k] =
          cont_.hi[k] > cont_.lo[k] ? (cont_.x[k] - cont_.lo[k]) / (cont_.hi[k] - cont_.lo[k]) : 0;
    }
    start_figure_ = Evaluate(z);
    if (n == 0 || Done()) return best_figure_;
    for (nlopt_algorithm algorithm : {NLOPT_GN_DIRECT_L, NLOPT_LN_COBYLA}) {
      const int budget = algorithm == NLOPT_GN_DIRECT_L ? global_evaluations : local_evaluations;
      if (budget <= 0) continue;
      NloptHandle opt(nlopt_create(algorithm, n));
      if (!opt) throw Error("worst-case search", "NLopt could not create the optimiser");
      if (nlopt_set_lower_bounds1(opt.get(), 0.0) != NLOPT_SUCCESS ||
          nlopt_set_upper_bounds1(opt.get(), 1.0) != NLOPT_SUCCESS ||
          nlopt_set_max_objective(opt.get(), &Search::Callback, this) != NLOPT_SUCCESS ||
          nlopt_set_maxeval(opt.get(), budget) != NLOPT_SUCCESS) {
        throw Error("worst-case search", "NLopt refused the problem");
      }
      if (algorithm == NLOPT_LN_COBYLA) {
        nlopt_set_initial_step1(opt.get(), 0.1);
        // Local: from the best point so far.
        const CampaignDraw::Continuous c = best_draw_.GetContinuous(spec_);
        for (unsigned k = 0; k < n; ++k) {
          z[k] =
              cont_.hi[k] > cont_.lo[k] ? (c.x[k] - cont_.lo[k]) / (cont_.hi[k] - cont_.lo[k]) : 0;
        }
      }
      double value = 0;
      opt_for_stop_ = opt.get();
      const nlopt_result result = nlopt_optimize(opt.get(), z.data(), &value);
      if (error_) std::rethrow_exception(error_);
      if (result < 0 && result != NLOPT_ROUNDOFF_LIMITED && result != NLOPT_FORCED_STOP) {
        throw Error("worst-case search", "NLopt failed (code " + std::to_string(result) + ")");
      }
      if (Done()) break;
    }
    return best_figure_;
  }

  bool Done() const {
    // Nothing is worse than a missed fault or a false alarm: stop at the first one.
    if (target_.fault_free) return best_figure_ >= 2;
    return best_figure_ > spec_.fault_runs.after_onset_s;
  }

  const CampaignDraw& best_draw() const { return best_draw_; }
  const CampaignRecord& best_record() const { return best_record_; }
  double best_figure() const { return best_figure_; }
  double start_figure() const { return start_figure_; }
  int evaluations() const { return evaluations_; }

 private:
  static double Callback(unsigned n, const double* z, double* grad, void* data) {
    (void)grad;  // derivative-free algorithms only
    auto* self = static_cast<Search*>(data);
    try {
      const double f = self->Evaluate(std::vector<double>(z, z + n));
      if (self->Done()) nlopt_force_stop(self->opt_for_stop_);
      return f;
    } catch (...) {
      self->error_ = std::current_exception();
      return 0;
    }
  }

  const CampaignSpec& spec_;
  const CampaignFdiFactory& factory_;
  Target target_;
  CampaignDraw base_;
  CampaignDraw::Continuous cont_;
  CampaignDraw best_draw_;
  CampaignRecord best_record_;
  double best_figure_ = 0, start_figure_ = 0;
  int evaluations_ = 0;
  std::exception_ptr error_;
  nlopt_opt opt_for_stop_ = nullptr;
};

std::vector<CampaignDraw> StartDraws(const CampaignSpec& spec, const Target& t, int starts) {
  std::vector<CampaignDraw> out;
  const FaultRunsSpec& f = spec.fault_runs;
  for (int i = 0; i < f.count && static_cast<int>(out.size()) < starts; ++i) {
    CampaignDraw d = DrawCampaignScenario(spec, static_cast<std::uint64_t>(i));
    if (t.fault_free) {
      // A run's conditions without its fault: fault-free time with the run's steps and its
      // disturbance (runs with one, the closest to a false alarm).
      if (!d.disturbance.present && f.disturbance.probability > 0) continue;
      d.fault = CampaignFault::kNone;
      d.sensor = -1;
      d.sensor_value = 0;
      out.push_back(d);
    } else if (d.fault == t.fault) {
      out.push_back(d);
    }
  }
  return out;
}

WorstCase SearchTarget(const CampaignSpec& spec, const CampaignFdiFactory& factory, const Target& t,
                       const WorstCaseOptions& o) {
  WorstCase w;
  w.target = t.name;
  bool have = false;
  for (const CampaignDraw& start : StartDraws(spec, t, o.starts)) {
    Search s(spec, factory, t, start);
    s.Run(o.global_evaluations, o.local_evaluations);
    w.evaluations += s.evaluations();
    if (!have || s.best_figure() > w.figure) {
      have = true;
      w.figure = s.best_figure();
      w.draw = s.best_draw();
      w.record = s.best_record();
      w.start_figure = s.start_figure();
    }
    if (s.Done()) break;
  }
  if (!have) throw Error("worst-case search", "no start draw for " + t.name);
  w.scenario = BuildCampaignScenario(spec, w.draw);
  w.missed = !t.fault_free && w.figure > spec.fault_runs.after_onset_s;
  w.false_alarm = t.fault_free && !w.record.false_alarms.empty();
  w.scenario.name = "worst-" + t.name;
  w.scenario.description = "Worst case found by `anfis campaign --worst` for " + t.name + " (" +
                           w.Brief() + "): " + DescribeDraw(w.draw) + ".";
  return w;
}

}  // namespace

bool WorstCaseOptions::IsValid(std::string* error) const {
  if (starts < 1 || global_evaluations < 0 || local_evaluations < 0 || jobs < 1) {
    *error = "needs starts >= 1, evaluations >= 0 and jobs >= 1";
    return false;
  }
  return true;
}

std::string WorstCase::Brief() const {
  if (target == "fault_free") {
    return false_alarm ? "a false alarm: " +
                             std::string(CampaignAlarmName(record.false_alarms.front().alarm)) +
                             " at " + FormatShortest(record.false_alarms.front().t_s) + " s"
                       : "closeness " + FormatFixedPrintf(figure, 3) + " of 2, no alarm";
  }
  if (missed) {
    return std::string("missed: ") +
           (record.alarm == CampaignAlarm::kNone
                ? "no alarm"
                : std::string("alarm ") + CampaignAlarmName(record.alarm));
  }
  return "alarm " + FormatShortest(figure) + " s after the onset";
}

std::vector<WorstCase> SearchWorstCases(const CampaignSpec& spec, const CampaignFdiFactory& factory,
                                        const WorstCaseOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error("worst-case options", why);
  if (spec.fault_runs.count == 0)
    throw Error(spec.source, "the worst-case search needs fault runs");
  std::vector<Target> targets;
  bool seen[kCampaignFaultCount] = {};
  for (const FaultClassSpec& c : spec.fault_runs.classes) seen[static_cast<int>(c.fault)] = true;
  for (int k = 0; k < kCampaignFaultCount; ++k) {
    const auto f = static_cast<CampaignFault>(k);
    if (seen[k] && f != CampaignFault::kNone) targets.push_back({CampaignFaultName(f), false, f});
  }
  targets.push_back({"fault_free", true, CampaignFault::kNone});
  std::vector<std::unique_ptr<WorstCase>> found(targets.size());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto work = [&]() {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= targets.size()) return;
      try {
        found[k] = std::make_unique<WorstCase>(SearchTarget(spec, factory, targets[k], o));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (o.progress != nullptr) {
        o.progress(o.progress_context, found[k]->target + ": " + found[k]->Brief() + " (" +
                                           std::to_string(found[k]->evaluations) + " runs)");
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min<int>(o.jobs, static_cast<int>(targets.size())); ++t)
    threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  std::vector<WorstCase> out;
  for (auto& w : found) out.push_back(std::move(*w));
  return out;
}

}  // namespace anfis::validation
