// The HTML form of the campaign report (campaign_report.h): the Markdown's tables and the plots
// (alarm delay CDFs per class, the confusion matrix, the fault-free alarms over the cumulated
// fault-free hours, the worst cases) in one self-contained file.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/number_format.h"
#include "anfis/report/html.h"
#include "anfis/report/summary_plots.h"
#include "anfis/validation/campaign_report.h"
#include "campaign_cells.h"

namespace anfis::validation {

namespace {

// Renders `script` to <scratch>/<name>.svg and inlines it.
void Picture(HtmlPage* page, const PlotScript& script, const std::string& scratch,
             const std::string& name, const PlotOptions& options) {
  const std::string path = scratch + "/" + name + ".svg";
  RenderPlot(script, path, options);
  page->InlineSvg(ReadFile(path));
}

}  // namespace

std::string CampaignHtml(const CampaignFigures& f, const std::string& scratch) {
  HtmlPage page("FDI evaluation campaign: " + f.spec);
  page.Heading(1, "FDI evaluation campaign");
  page.Paragraph("anfis campaign --spec " + f.spec + " (FDI: " + f.fdi_code + "). " +
                 std::to_string(f.fault_runs) + " fault runs, " + std::to_string(f.days) +
                 " fault-free days, " + FormatFixedPrintf(f.fault_free_h, 1) +
                 " h of fault-free time.");
  if (!f.description.empty()) page.Paragraph(f.description);
  page.Paragraph(std::string(f.passed() ? "Passed" : "FAILED") + ": " + std::to_string(f.failures) +
                 " failure(s) of " + std::to_string(f.criteria.size()) + " criteria.");

  page.Heading(2, "Detection and identification per class");
  page.Paragraph(
      "Rates with their 95 % Wilson interval; delays after the onset in s as median / "
      "p90 / p99 / max.");
  std::vector<std::vector<std::string>> rows;
  auto row = [&rows](const std::string& name, const ClassFigures& c) {
    rows.push_back({name, std::to_string(c.runs), cells::Rate(c.detected, c.runs, c.detection_ci),
                    cells::Rate(c.identified, c.runs, c.identification_ci), cells::Delays(c.f_act),
                    cells::Delays(c.identification), cells::Delays(c.alarm)});
  };
  for (const ClassFigures& c : f.classes) row(CampaignFaultName(c.fault), c);
  row("all faults", f.overall);
  page.Table(
      {"class", "runs", "detected", "identified correctly", "F_ACT", "identification", "alarm"},
      rows, "lrrrrrr");

  PlotOptions options;
  options.width_px = 900;
  options.panel_height_px = 420;
  std::vector<CdfSeries> delays;
  for (const ClassFigures& c : f.classes) {
    if (c.fault != CampaignFault::kNone)
      delays.push_back({CampaignFaultName(c.fault), c.alarm_delays_s});
  }
  if (!delays.empty()) {
    options.title = "Alarm delay after the onset, correctly identified runs";
    Picture(&page, CdfPlotScript(delays, "alarm delay (s)", options), scratch, "delays", options);
  }

  page.Heading(2, "Correct identification by operating point");
  std::vector<std::string> band_header = {"class"};
  for (int b = 0; b < 4; ++b) {
    band_header.push_back(cells::BandHeader(f, b));
  }
  std::vector<std::vector<std::string>> band_rows;
  for (std::size_t k = 0; k < f.classes.size(); ++k) {
    if (f.classes[k].fault == CampaignFault::kNone) continue;
    std::vector<std::string> row_cells = {CampaignFaultName(f.classes[k].fault)};
    for (std::size_t b = 0; b < 4; ++b) row_cells.push_back(cells::BandCell(f, k, b));
    band_rows.push_back(row_cells);
  }
  page.Table(band_header, band_rows, "lrrrr");

  page.Heading(2, "Confusion matrix");
  page.Paragraph(
      "Rows: the true class (sensor faults by sensor); columns: the first alarm at or "
      "after the onset.");
  std::vector<std::string> row_labels, column_labels;
  std::vector<std::vector<double>> values;
  for (int a = 0; a < kCampaignAlarmCount; ++a) {
    column_labels.push_back(CampaignAlarmName(static_cast<CampaignAlarm>(a)));
  }
  std::vector<std::vector<std::string>> matrix_rows;
  for (int r = 0; r < kConfusionRows; ++r) {
    long long n = 0;
    for (int a = 0; a < kCampaignAlarmCount; ++a) n += f.confusion[r][a];
    if (n == 0) continue;
    row_labels.push_back(ConfusionRowName(r));
    std::vector<double> v;
    std::vector<std::string> row_cells = {ConfusionRowName(r)};
    for (int a = 0; a < kCampaignAlarmCount; ++a) {
      v.push_back(static_cast<double>(f.confusion[r][a]));
      row_cells.push_back(std::to_string(f.confusion[r][a]));
    }
    values.push_back(v);
    matrix_rows.push_back(row_cells);
  }
  std::vector<std::string> header = {"true \\ alarmed"};
  header.insert(header.end(), column_labels.begin(), column_labels.end());
  page.Table(header, matrix_rows, "l" + std::string(column_labels.size(), 'r'));
  if (!values.empty()) {
    options.title = "Confusion matrix (runs)";
    Picture(
        &page,
        MatrixPlotScript(row_labels, column_labels, values, "first alarm", "true class", options),
        scratch, "confusion", options);
  }

  page.Heading(2, "False alarms");
  page.Paragraph(std::to_string(f.false_alarms) + " false alarm(s) in " +
                 FormatFixedPrintf(f.fault_free_h, 1) +
                 " h of fault-free time: " + FormatFixedPrintf(f.false_alarms_per_1000h, 2) +
                 " per 1000 h [" + FormatFixedPrintf(f.false_alarms_per_1000h_ci.lo, 2) + ", " +
                 FormatFixedPrintf(f.false_alarms_per_1000h_ci.hi, 2) + "]; " +
                 std::to_string(f.days_with_alarm) + " of " + std::to_string(f.days) +
                 " days with an alarm.");
  if (f.fault_free_h > 0) {
    // Each alarm at its cumulated fault-free hour and the count so far: the slope is the rate.
    std::vector<EventSeries> events;
    for (int a = 1; a < kCampaignAlarmCount; ++a) {
      EventSeries s{CampaignAlarmName(static_cast<CampaignAlarm>(a)), {}, {}};
      int so_far = 0;
      for (const auto& x : f.fault_free_alarms) {
        ++so_far;
        if (static_cast<int>(x.alarm.alarm) == a) {
          s.x.push_back(x.at_cumulated_h);
          s.y.push_back(static_cast<double>(so_far));
        }
      }
      if (!s.x.empty()) events.push_back(s);
    }
    if (events.empty()) events.push_back({"none", {}, {}});
    options.title = "False alarms over the cumulated fault-free time";
    options.panel_height_px = 300;
    Picture(&page,
            EventPlotScript(events, "cumulated fault-free time (h)", "false alarms so far",
                            std::make_pair(0.0, f.fault_free_h), options),
            scratch, "false_alarms", options);
    std::vector<std::vector<std::string>> list;
    for (const auto& x : f.fault_free_alarms) {
      if (list.size() >= 30) break;
      list.push_back({std::to_string(x.index),
                      x.day ? "day" : std::string("pre-onset, ") + CampaignFaultName(x.fault),
                      CampaignAlarmName(x.alarm.alarm), FormatShortest(x.alarm.t_s)});
    }
    if (!list.empty()) page.Table({"scenario", "run", "alarm", "at (s)"}, list, "rllr");
  }

  page.Heading(2, "Worst cases");
  std::vector<std::vector<std::string>> worst;
  for (std::size_t k = 0; k < f.classes.size(); ++k) {
    if (f.classes[k].fault == CampaignFault::kNone) continue;
    std::string cell;
    for (const auto& w : f.longest_alarm_delays[k]) {
      cell += (cell.empty() ? "" : "; ") + std::to_string(w.index) + ": " +
              FormatShortest(w.value) + " s";
    }
    worst.push_back({CampaignFaultName(f.classes[k].fault), cell.empty() ? "-" : cell});
  }
  page.Table({"class", "longest alarm delays (scenario: s after the onset)"}, worst, "ll");
  std::string calls;
  for (const auto& w : f.closest_calls) {
    calls += (calls.empty() ? "" : "; ") + std::to_string(w.index) + ": " +
             FormatFixedPrintf(w.value, 3);
  }
  page.Paragraph(
      "Closest calls of the fault-free time without an alarm (closeness in [0, 2), 2 = the "
      "alarm fires): " +
      (calls.empty() ? std::string("-") : calls) + ".");

  page.Heading(2, "Criteria");
  std::string criteria;
  for (const auto& c : f.criteria) criteria += c.Line() + "\n";
  page.Preformatted(criteria.empty() ? "None given.\n" : criteria);
  return page.Render();
}

}  // namespace anfis::validation
