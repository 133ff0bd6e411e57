#include "anfis/validation/campaign_report.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "anfis/core/util/number_format.h"
#include "anfis/report/junit.h"
#include "anfis/report/progress.h"
#include "campaign_cells.h"

namespace anfis::validation {

namespace {

using cells::Delays;
using cells::Pct;
using cells::Rate;
using cells::Seconds;

int ConfusionRow(const CampaignRecord& r) {
  if (IsSensorFault(r.fault)) return 4 + std::max(0, std::min(2, r.sensor));
  if (r.fault == CampaignFault::kNone) return 7;
  return static_cast<int>(r.fault);  // the four valve faults come first in both enums
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return -1;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

void Finish(ClassFigures* c, const std::vector<double>& t_dt, const std::vector<double>& t_it,
            const std::vector<const CampaignRecord*>& runs) {
  c->detection_ci = WilsonInterval(c->detected, c->runs);
  c->identification_ci = WilsonInterval(c->identified, c->runs);
  c->f_act = Summarize(c->f_act_delays_s);
  c->identification = Summarize(c->identification_delays_s);
  c->alarm = Summarize(c->alarm_delays_s);
  c->noise_bound = Summarize(c->noise_bounds_s);
  c->delay_ratio = Summarize(c->delay_over_bound);
  c->identification_bound = Summarize(c->identification_bounds_s);
  c->identification_delay_ratio = Summarize(c->delay_over_identification_bound);
  c->separable_identification_ci = WilsonInterval(c->separable_identified, c->separable);
  c->mean_t_dt_s = Mean(t_dt);
  c->mean_t_it_s = Mean(t_it);
  if (runs.empty()) return;
  const double n = static_cast<double>(runs.size());
  for (const CampaignRecord* r : runs) {
    c->mean_r_fd += r->r_fd / n;
    c->mean_r_fi += r->r_fi / n;
    c->mean_r_td += r->r_td / n;
    c->mean_r_ti += r->r_ti / n;
    c->mean_r_mi += r->r_mi / n;
  }
}

// Adds the fault run `r` to `c` (and its DAMADICS times to the lists).
void Add(const CampaignRecord& r, ClassFigures* c, std::vector<double>* t_dt,
         std::vector<double>* t_it, std::vector<const CampaignRecord*>* runs) {
  ++c->runs;
  runs->push_back(&r);
  if (r.detected()) ++c->detected;
  if (r.identified()) {
    ++c->identified;
    c->alarm_delays_s.push_back(r.alarm_s - r.onset_s);
  }
  if (r.onset_s >= 0 && r.f_act_s >= 0) c->f_act_delays_s.push_back(r.f_act_s - r.onset_s);
  if (r.onset_s >= 0 && r.identified_s >= 0) {
    c->identification_delays_s.push_back(r.identified_s - r.onset_s);
  }
  if (r.noise_bound_s > 0) {
    c->noise_bounds_s.push_back(r.noise_bound_s);
    if (r.identified()) c->delay_over_bound.push_back((r.alarm_s - r.onset_s) / r.noise_bound_s);
  }
  if (r.identification_bound_s > 0) {
    ++c->separable;
    c->identification_bounds_s.push_back(r.identification_bound_s);
    if (r.identified()) {
      ++c->separable_identified;
      c->delay_over_identification_bound.push_back((r.alarm_s - r.onset_s) /
                                                   r.identification_bound_s);
    }
  } else if (r.identified() && IsValveFault(r.fault)) {
    ++c->identified_before_bound;
  }
  if (r.t_dt_s >= 0) t_dt->push_back(r.t_dt_s);
  if (r.t_it_s >= 0) t_it->push_back(r.t_it_s);
  if (r.overflow) ++c->overflows;
}

std::string Fraction(double x) { return FormatFixedPrintf(x, 4); }
std::string MeanTime(double x) { return x < 0 ? "-" : FormatFixedPrintf(x, 1); }

}  // namespace

std::string CampaignFigures::Criterion::Line() const {
  return std::string(passed ? "PASS " : "FAIL ") + name + " (" + measured + ")";
}

const char* ConfusionRowName(int row) {
  static const char* const kNames[kConfusionRows] = {"stuck_at_minimum",
                                                     "stuck_at_maximum",
                                                     "stuck_at_last_position",
                                                     "controller_failure",
                                                     "sensor_L1",
                                                     "sensor_L2",
                                                     "sensor_L3",
                                                     "none"};
  return row >= 0 && row < kConfusionRows ? kNames[row] : "unknown";
}

CampaignFigures ComputeCampaignFigures(const CampaignSpec& spec, const CampaignResults& results) {
  CampaignFigures f;
  f.spec = results.header.spec;
  f.description = spec.description;
  f.fdi_code = results.header.fdi_code;
  f.noise_false_alarm_rate = spec.noise_false_alarm_rate;
  std::vector<double> t_dt[kCampaignFaultCount], t_it[kCampaignFaultCount], all_dt, all_it;
  std::vector<const CampaignRecord*> runs[kCampaignFaultCount], all_runs;
  ClassFigures per[kCampaignFaultCount];
  for (int k = 0; k < kCampaignFaultCount; ++k) per[k].fault = static_cast<CampaignFault>(k);
  f.overall.fault = CampaignFault::kNone;
  for (const CampaignRecord& r : results.records) {
    if (r.day) {
      ++f.days;
      if (!r.false_alarms.empty()) ++f.days_with_alarm;
    } else {
      ++f.fault_runs;
      Add(r, &per[static_cast<int>(r.fault)], &t_dt[static_cast<int>(r.fault)],
          &t_it[static_cast<int>(r.fault)], &runs[static_cast<int>(r.fault)]);
      if (r.fault != CampaignFault::kNone) Add(r, &f.overall, &all_dt, &all_it, &all_runs);
      ++f.confusion[ConfusionRow(r)][static_cast<int>(r.alarm)];
    }
    for (const FalseAlarm& a : r.false_alarms) {
      // The cumulated fault-free hours at the alarm: those before this record, plus the part of
      // this record's fault-free time before the alarm.
      f.fault_free_alarms.push_back({r.index, r.day, r.fault, a, f.fault_free_h + a.t_s / 3600.0});
    }
    f.fault_free_h += r.fault_free_h;
    f.false_alarms += static_cast<int>(r.false_alarms.size());
  }
  for (int k = 0; k < kCampaignFaultCount; ++k) {
    if (per[k].runs == 0) continue;
    Finish(&per[k], t_dt[k], t_it[k], runs[k]);
    f.classes.push_back(per[k]);
  }
  Finish(&f.overall, all_dt, all_it, all_runs);
  if (f.fault_free_h > 0) {
    f.false_alarms_per_1000h = 1000.0 * f.false_alarms / f.fault_free_h;
    const auto hours = static_cast<long long>(std::max(1.0, std::round(f.fault_free_h)));
    const Interval ci = WilsonInterval(std::min<long long>(f.false_alarms, hours), hours);
    f.false_alarms_per_1000h_ci = {1000 * ci.lo, 1000 * ci.hi};
  }
  f.days_with_alarm_ci = WilsonInterval(f.days_with_alarm, f.days);

  // By operating point.
  double lo = 0, hi = 0;
  bool any = false;
  for (const CampaignRecord& r : results.records) {
    if (r.day) continue;
    lo = any ? std::min(lo, r.h3_cm) : r.h3_cm;
    hi = any ? std::max(hi, r.h3_cm) : r.h3_cm;
    any = true;
  }
  for (int b = 0; b <= 4; ++b) f.band_edges_cm[b] = lo + (hi - lo) * b / 4.0;
  for (const ClassFigures& c : f.classes) {
    std::array<int, 4> ide{0, 0, 0, 0}, band{0, 0, 0, 0};
    std::array<std::vector<double>, 4> bounds;
    for (const CampaignRecord& r : results.records) {
      if (r.day || r.fault != c.fault) continue;
      const auto b = static_cast<std::size_t>(
          hi > lo ? std::min(3, static_cast<int>(4 * (r.h3_cm - lo) / (hi - lo))) : 0);
      ++band[b];
      if (r.identified()) ++ide[b];
      if (r.noise_bound_s > 0) bounds[b].push_back(r.noise_bound_s);
    }
    f.band_identified.push_back(ide);
    f.band_runs.push_back(band);
    std::array<double, 4> medians{};
    for (std::size_t b = 0; b < 4; ++b) medians[b] = Quantile(bounds[b], 0.5);
    f.band_noise_bound.push_back(medians);
  }

  // Worst cases.
  for (const ClassFigures& c : f.classes) {
    std::vector<CampaignFigures::Worst> w;
    for (const CampaignRecord& r : results.records) {
      if (!r.day && r.fault == c.fault && r.identified())
        w.push_back({r.index, r.alarm_s - r.onset_s});
    }
    std::stable_sort(w.begin(), w.end(),
                     [](const auto& a, const auto& b) { return a.value > b.value; });
    if (w.size() > 3) w.resize(3);
    f.longest_alarm_delays.push_back(w);
  }
  for (const CampaignRecord& r : results.records) {
    if (r.fault_free_h > 0 && r.false_alarms.empty()) {
      f.closest_calls.push_back({r.index, std::max(r.actuator_closeness, r.sensor_closeness)});
    }
  }
  std::stable_sort(f.closest_calls.begin(), f.closest_calls.end(),
                   [](const auto& a, const auto& b) { return a.value > b.value; });
  if (f.closest_calls.size() > 5) f.closest_calls.resize(5);

  // Criteria.
  auto check = [&f](bool ok, const std::string& name, const std::string& measured) {
    f.criteria.push_back({name, measured, ok});
    if (!ok) ++f.failures;
  };
  const CampaignCriteria& cr = spec.criteria;
  for (const ClassFigures& c : f.classes) {
    const ClassCriteria& k = cr.per_class[static_cast<int>(c.fault)];
    const std::string name = CampaignFaultName(c.fault);
    const double det = c.runs > 0 ? static_cast<double>(c.detected) / c.runs : 0;
    const double ide = c.runs > 0 ? static_cast<double>(c.identified) / c.runs : 0;
    if (k.min_detection_rate >= 0) {
      check(det >= k.min_detection_rate,
            name + ": detection rate >= " + Pct(k.min_detection_rate) + " %", Pct(det) + " %");
    }
    if (k.min_identification_rate >= 0) {
      check(ide >= k.min_identification_rate,
            name + ": correct identification >= " + Pct(k.min_identification_rate) + " %",
            Pct(ide) + " %");
    }
    if (k.max_p95_alarm_delay_s >= 0) {
      check(c.alarm.n > 0 && c.alarm.p95 <= k.max_p95_alarm_delay_s,
            name + ": p95 alarm delay <= " + FormatShortest(k.max_p95_alarm_delay_s) + " s",
            c.alarm.n > 0 ? Seconds(c.alarm.p95) + " s" : "no alarm");
    }
  }
  for (int k = 0; k < kCampaignFaultCount; ++k) {
    const ClassCriteria& c = cr.per_class[k];
    const bool set =
        c.min_detection_rate >= 0 || c.min_identification_rate >= 0 || c.max_p95_alarm_delay_s >= 0;
    if (set && per[k].runs == 0) {
      check(false, std::string(CampaignFaultName(static_cast<CampaignFault>(k))) + ": has criteria",
            "no run");
    }
  }
  if (cr.min_overall_identification_rate >= 0) {
    const double ide =
        f.overall.runs > 0 ? static_cast<double>(f.overall.identified) / f.overall.runs : 0;
    check(ide >= cr.min_overall_identification_rate,
          "all faults: correct identification >= " + Pct(cr.min_overall_identification_rate) + " %",
          Pct(ide) + " %");
  }
  if (cr.max_false_alarms_per_1000h >= 0) {
    check(f.false_alarms_per_1000h <= cr.max_false_alarms_per_1000h,
          "false alarms per 1000 h <= " + FormatShortest(cr.max_false_alarms_per_1000h),
          FormatFixedPrintf(f.false_alarms_per_1000h, 2));
  }
  return f;
}

std::string CampaignMarkdown(const CampaignFigures& f) {
  std::string s = "# FDI evaluation campaign\n\n";
  s += "`anfis campaign --spec " + f.spec + "` (FDI: " + f.fdi_code + ")\n\n";
  if (!f.description.empty()) s += f.description + "\n\n";
  s += std::to_string(f.fault_runs) + " fault runs, " + std::to_string(f.days) +
       " fault-free days; " + FormatFixedPrintf(f.fault_free_h, 1) + " h of fault-free time.\n\n";

  s += "## Detection and identification per class\n\n";
  s += "Rates with their 95 % Wilson interval; delays after the onset in s as median / p90 / "
       "p99 / max.\n\n";
  SummaryTable t({{"class", SummaryTable::Align::kLeft},
                  {"runs"},
                  {"detected"},
                  {"identified correctly"},
                  {"F_ACT"},
                  {"identification"},
                  {"alarm"},
                  {"overflow"}});
  auto row = [&t](const std::string& name, const ClassFigures& c) {
    t.AddRow({name, std::to_string(c.runs), Rate(c.detected, c.runs, c.detection_ci),
              Rate(c.identified, c.runs, c.identification_ci), Delays(c.f_act),
              Delays(c.identification), Delays(c.alarm), std::to_string(c.overflows)});
  };
  for (const ClassFigures& c : f.classes) row(CampaignFaultName(c.fault), c);
  row("all faults", f.overall);
  s += t.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact) + "\n";
  s += "For class none (fault-free throughout), \"detected\" counts the runs with a false "
       "alarm.\n\n";

  s += "## Against the noise limit\n\nThe delay the sensor noise allows (a one-sample test at " +
       FormatShortest(f.noise_false_alarm_rate) +
       " false alarms per sample on the difference of the readings with and without the fault, "
       "docs/campaign.md), in s after the onset, and the alarm delay of the correctly identified "
       "runs over it; median / p95 / max.\n\n";
  SummaryTable nb({{"class", SummaryTable::Align::kLeft},
                   {"runs with a bound"},
                   {"noise bound (s)"},
                   {"alarm delay / bound"}});
  auto ratio = [](const Distribution& d) {
    if (d.n == 0) return std::string("-");
    return FormatFixedPrintf(d.median, 2) + " / " + FormatFixedPrintf(d.p95, 2) + " / " +
           FormatFixedPrintf(d.max, 2);
  };
  auto bound = [](const Distribution& d) {
    if (d.n == 0) return std::string("-");
    return Seconds(d.median) + " / " + Seconds(d.p95) + " / " + Seconds(d.max);
  };
  for (const ClassFigures& c : f.classes) {
    if (c.fault == CampaignFault::kNone) continue;
    nb.AddRow({CampaignFaultName(c.fault), std::to_string(c.noise_bound.n), bound(c.noise_bound),
               ratio(c.delay_ratio)});
  }
  s += nb.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact) + "\n";

  s +=
      "## Against the disturbance limit\n\nThe delay at which an ideal test (the plant, the change "
      "time and the healthy path known) tells the valve fault from every tank-1 drain or inflow "
      "the rig can have, at " +
      FormatShortest(f.noise_false_alarm_rate) +
      " false alarms (docs/campaign.md, \"The disturbance limit\"), in s after the onset; the "
      "separable runs (those where it is reached before the first alarm), how many of them are "
      "identified correctly, and their alarm delay over the bound (median / p95 / max); "
      "\"ahead\" counts the runs identified before the bound was reached.\n\n";
  SummaryTable ib({{"class", SummaryTable::Align::kLeft},
                   {"separable runs"},
                   {"identified of them"},
                   {"ahead"},
                   {"identification bound (s)"},
                   {"alarm delay / bound"}});
  for (const ClassFigures& c : f.classes) {
    if (!IsValveFault(c.fault)) continue;
    ib.AddRow({CampaignFaultName(c.fault), std::to_string(c.separable),
               Rate(c.separable_identified, c.separable, c.separable_identification_ci),
               std::to_string(c.identified_before_bound), bound(c.identification_bound),
               ratio(c.identification_delay_ratio)});
  }
  s += ib.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact) + "\n";

  s += "## Correct identification by operating point\n\nThe fault runs by their h3 set point at "
       "t = 0, in four equal bands: identified / runs.\n\n";
  std::vector<SummaryTable::Column> bands = {{"class", SummaryTable::Align::kLeft}};
  for (int b = 0; b < 4; ++b) {
    bands.push_back({cells::BandHeader(f, b)});
  }
  SummaryTable op(bands);
  for (std::size_t k = 0; k < f.classes.size(); ++k) {
    if (f.classes[k].fault == CampaignFault::kNone) continue;
    std::vector<std::string> row_cells = {CampaignFaultName(f.classes[k].fault)};
    for (std::size_t b = 0; b < 4; ++b) row_cells.push_back(cells::BandCell(f, k, b));
    op.AddRow(row_cells);
  }
  s += op.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact) + "\n";
  s += "The median noise bound (s after the onset) in the same bands:\n\n";
  SummaryTable nbo(bands);
  for (std::size_t k = 0; k < f.classes.size(); ++k) {
    if (f.classes[k].fault == CampaignFault::kNone) continue;
    std::vector<std::string> row_cells = {CampaignFaultName(f.classes[k].fault)};
    for (std::size_t b = 0; b < 4; ++b) row_cells.push_back(Seconds(f.band_noise_bound[k][b]));
    nbo.AddRow(row_cells);
  }
  s += nbo.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact) + "\n";

  s += "## DAMADICS indices (means over the runs)\n\n";
  s += "t_dt, t_it: s from the onset to the last rising edge of F_ACT and of the alarm naming "
       "the true class; r_fd, r_fi: fraction of the pre-onset time with F_ACT, with any alarm "
       "up; r_td, r_ti: fraction of the post-onset time with F_ACT, with the right alarm up; "
       "r_mi: with a wrong alarm up.\n\n";
  SummaryTable d({{"class", SummaryTable::Align::kLeft},
                  {"t_dt"},
                  {"r_fd"},
                  {"r_td"},
                  {"t_it"},
                  {"r_fi"},
                  {"r_ti"},
                  {"r_mi"}});
  auto drow = [&d](const std::string& name, const ClassFigures& c) {
    d.AddRow({name, MeanTime(c.mean_t_dt_s), Fraction(c.mean_r_fd), Fraction(c.mean_r_td),
              MeanTime(c.mean_t_it_s), Fraction(c.mean_r_fi), Fraction(c.mean_r_ti),
              Fraction(c.mean_r_mi)});
  };
  for (const ClassFigures& c : f.classes) drow(CampaignFaultName(c.fault), c);
  drow("all faults", f.overall);
  s += d.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact) + "\n";

  s += "## Confusion matrix\n\nRows: the true class (sensor faults by sensor); columns: the "
       "first alarm at or after the onset.\n\n";
  std::vector<SummaryTable::Column> cols = {{"true \\ alarmed", SummaryTable::Align::kLeft}};
  for (int a = 0; a < kCampaignAlarmCount; ++a)
    cols.push_back({CampaignAlarmName(static_cast<CampaignAlarm>(a))});
  SummaryTable m(cols);
  for (int r = 0; r < kConfusionRows; ++r) {
    long long n = 0;
    for (int a = 0; a < kCampaignAlarmCount; ++a) n += f.confusion[r][a];
    if (n == 0) continue;
    std::vector<std::string> row_cells = {ConfusionRowName(r)};
    for (int a = 0; a < kCampaignAlarmCount; ++a)
      row_cells.push_back(std::to_string(f.confusion[r][a]));
    m.AddRow(row_cells);
  }
  s += m.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact) + "\n";

  s += "## False alarms\n\n";
  s += std::to_string(f.false_alarms) + " false alarm(s) in " +
       FormatFixedPrintf(f.fault_free_h, 1) +
       " h of fault-free time: " + FormatFixedPrintf(f.false_alarms_per_1000h, 2) +
       " per 1000 h [" + FormatFixedPrintf(f.false_alarms_per_1000h_ci.lo, 2) + ", " +
       FormatFixedPrintf(f.false_alarms_per_1000h_ci.hi, 2) + "]";
  if (f.days > 0) {
    s += "; " + std::to_string(f.days_with_alarm) + " of " + std::to_string(f.days) +
         " days with an alarm (" + Rate(f.days_with_alarm, f.days, f.days_with_alarm_ci) + ")";
  }
  s += ".\n\n";
  if (!f.fault_free_alarms.empty()) {
    SummaryTable a({{"scenario"},
                    {"run", SummaryTable::Align::kLeft},
                    {"alarm", SummaryTable::Align::kLeft},
                    {"at (s)"}});
    std::size_t shown = 0;
    for (const auto& x : f.fault_free_alarms) {
      if (++shown > 30) break;
      a.AddRow({std::to_string(x.index),
                x.day ? "day" : std::string("pre-onset, ") + CampaignFaultName(x.fault),
                CampaignAlarmName(x.alarm.alarm), FormatShortest(x.alarm.t_s)});
    }
    s += a.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact);
    if (f.fault_free_alarms.size() > 30) {
      s +=
          "\n(" + std::to_string(f.fault_free_alarms.size() - 30) + " more in the results file.)\n";
    }
    s += "\n";
  }

  s += "## Worst cases\n\n";
  s += "Longest alarm delays (scenario: s after the onset; `anfis campaign --emit-scenario` "
       "writes any of them):\n\n";
  for (std::size_t k = 0; k < f.classes.size(); ++k) {
    if (f.classes[k].fault == CampaignFault::kNone) continue;
    s += "- " + std::string(CampaignFaultName(f.classes[k].fault)) + ":";
    if (f.longest_alarm_delays[k].empty()) s += " none identified";
    for (const auto& w : f.longest_alarm_delays[k]) {
      s += " " + std::to_string(w.index) + ": " + FormatShortest(w.value) + " s;";
    }
    s += "\n";
  }
  s += "\nClosest calls of the fault-free time without an alarm (closeness in [0, 2), 2 = the "
       "alarm fires):";
  for (const auto& w : f.closest_calls) {
    s += " " + std::to_string(w.index) + ": " + FormatFixedPrintf(w.value, 3) + ";";
  }
  s += "\n\n## Criteria\n\n";
  if (f.criteria.empty()) s += "None given.\n";
  for (const auto& c : f.criteria) s += "- " + c.Line() + "\n";
  s += "\n" + std::string(f.passed() ? "passed" : "FAILED") + ": " + std::to_string(f.failures) +
       " failure(s)\n";
  return s;
}

std::string CampaignJUnitXml(const CampaignFigures& f) {
  std::vector<JUnitCase> cases;
  for (const auto& c : f.criteria) {
    JUnitCase j;
    j.name = c.name;
    if (!c.passed) j.problems.push_back("measured " + c.measured);
    cases.push_back(j);
  }
  return JUnitXml("anfis.campaign", cases);
}

}  // namespace anfis::validation
