// anfis campaign: the FDI evaluation campaign (validation/campaign_*.h, docs/campaign.md).
//
//   anfis campaign --spec s.json [-o results.jsonl] [--report r.md] [--html r.html]
//                  [--junit j.xml] [--shard K/N] [--jobs N] [--generated double|float]
//   anfis campaign --spec s.json --emit-scenario i -o scenario.json
//   anfis campaign --spec s.json --worst --worst-dir dir [--worst-evaluations N] [--report r.md]
//   anfis campaign merge --spec s.json results... [--report r.md] [--html r.html] [--junit j.xml]
//
// A run exits 1 when a criterion of the spec fails (after writing everything asked for); a
// shard writes only its results (the report needs every shard: `merge`).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/core/util/atomic_file.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/json_cursor.h"
#include "anfis/core/util/number_format.h"
#include "anfis/plant/scenario.h"
#include "anfis/report/plot.h"
#include "anfis/report/progress.h"
#include "anfis/validation/campaign_report.h"
#include "anfis/validation/campaign_results.h"
#include "anfis/validation/campaign_run.h"
#include "anfis/validation/campaign_worst.h"
#include "anfis/validation/generated_fdi.h"
#include "anfis/validation/host_fdi.h"
#include "campaign_command.h"

namespace anfis::cli {
namespace {

struct CampaignArgs {
  std::string spec;
  std::string fdi;     // overrides the spec's "fdi"
  std::string models;  // overrides the spec's "models"
  std::string results;
  std::string report;
  std::string html;
  std::string junit;
  std::string shard = "0/1";
  int jobs = 0;  // 0: every core
  std::string generated;
  long long emit_scenario = -1;
  bool worst = false;
  std::string worst_dir;
  int worst_evaluations = 80;
  int worst_starts = 2;
  bool quiet = false;
  std::vector<std::string> merge_inputs;
};

// The spec with --fdi and --models in place of its own paths (checked when they are loaded).
validation::CampaignSpec LoadSpec(const CampaignArgs& a) {
  validation::CampaignSpec spec = validation::LoadCampaignSpec(a.spec);
  if (!a.fdi.empty()) spec.fdi_path = a.fdi;
  if (!a.models.empty()) spec.models_dir = a.models;
  return spec;
}

// The command line the results and the report name: the spec and any override.
std::string SpecArgument(const CampaignArgs& a) {
  std::string s = a.spec;
  if (!a.fdi.empty()) s += " --fdi " + a.fdi;
  if (!a.models.empty()) s += " --models " + a.models;
  return s;
}

int Jobs(int requested) {
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void ParseShard(const std::string& text, int* k, int* n) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t used = 0;
    *k = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("");
    const std::string rest = text.substr(slash + 1);
    *n = std::stoi(rest, &used);
    if (used != rest.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw Error("--shard", "\"" + text + "\" is not K/N");
  }
  if (*n < 1 || *k < 0 || *k >= *n) {
    throw Error("--shard", "\"" + text + "\" needs 0 <= K < N");
  }
}

// The FDI that runs: the interpreter, or the generated code compiled for this run.
struct CampaignFdi {
  std::unique_ptr<validation::CampaignFdiFactory> factory;
  std::string code;
};

CampaignFdi MakeFdi(const validation::CampaignSpec& spec, const std::string& generated,
                    bool quiet) {
  const FdiConfig config = LoadFdiConfig(spec.fdi_path);
  CampaignFdi f;
  if (generated.empty()) {
    FdiObserverSet set = FdiObserverSet::Load(spec.models_dir, config.sample_time_s,
                                              config.band_min_cm, config.band_max_cm);
    f.factory = std::make_unique<validation::HostCampaignFdi>(std::move(set), config);
    f.code = "interpreter";
  } else {
    f.factory =
        validation::MakeGeneratedCampaignFdi(spec.models_dir, spec.fdi_path, generated, quiet);
    f.code = "generated " + generated;
  }
  return f;
}

validation::CampaignResultsHeader Header(const validation::CampaignSpec& spec,
                                         const std::string& spec_arg, const std::string& code,
                                         int shard, int shards) {
  validation::CampaignResultsHeader h;
  h.spec = spec_arg;
  h.spec_fingerprint = spec.fingerprint;
  h.models_fingerprint = validation::ModelsFingerprint(spec.models_dir);
  h.fdi_fingerprint = validation::FileFingerprint(spec.fdi_path);
  h.fdi_code = code;
  h.scenarios = spec.scenario_count();
  h.shard = shard;
  h.shards = shards;
  return h;
}

// Checked before any long work: every output can be written.
void CheckWritable(const std::string& path, const char* option) {
  if (path.empty()) return;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir)) {
    throw Error(option, "folder \"" + dir.string() + "\" does not exist");
  }
}

void WriteReports(const validation::CampaignSpec& spec, const validation::CampaignResults& results,
                  const CampaignArgs& a) {
  const validation::CampaignFigures fig = validation::ComputeCampaignFigures(spec, results);
  const std::string md = validation::CampaignMarkdown(fig);
  std::printf("%s", md.c_str());
  if (!a.report.empty()) WriteFileAtomically(a.report, md);
  if (!a.junit.empty()) WriteFileAtomically(a.junit, validation::CampaignJUnitXml(fig));
  if (!a.html.empty()) {
    const std::string scratch = a.html + ".plots.tmp";
    std::filesystem::remove_all(scratch);
    std::filesystem::create_directories(scratch);
    std::string html;
    try {
      html = validation::CampaignHtml(fig, scratch);
    } catch (...) {
      std::filesystem::remove_all(scratch);
      throw;
    }
    std::filesystem::remove_all(scratch);
    WriteFileAtomically(a.html, html);
  }
  if (!fig.passed()) {
    throw Error(a.spec, std::to_string(fig.failures) + " campaign criterion(s) failed");
  }
}

struct ProgressContext {
  ProgressReporter* reporter;
};

void OnProgress(void* context, std::size_t done, std::size_t total) {
  (void)total;
  static_cast<ProgressContext*>(context)->reporter->Update(done, "");
}

void OnWorst(void* context, const std::string& line) {
  if (context != nullptr) std::fprintf(stderr, "campaign --worst: %s\n", line.c_str());
}

void EmitScenario(const validation::CampaignSpec& spec, const CampaignArgs& a) {
  if (a.results.empty()) throw Error("--emit-scenario", "needs -o <scenario.json>");
  if (a.emit_scenario >= spec.scenario_count()) {
    throw Error("--emit-scenario", std::to_string(a.emit_scenario) + " is not a scenario of " +
                                       a.spec + " (0.." +
                                       std::to_string(spec.scenario_count() - 1) + ")");
  }
  const validation::CampaignDraw d =
      validation::DrawCampaignScenario(spec, static_cast<std::uint64_t>(a.emit_scenario));
  plant::WriteScenarioFile(a.results, validation::BuildCampaignScenario(spec, d));
  std::printf("scenario %lld of %s: %s\nwritten to %s\n", a.emit_scenario, a.spec.c_str(),
              validation::DescribeDraw(d).c_str(), a.results.c_str());
}

void Worst(const validation::CampaignSpec& spec, const CampaignArgs& a) {
  if (a.worst_dir.empty()) throw Error("--worst", "needs --worst-dir <folder> for the scenarios");
  const CampaignFdi fdi = MakeFdi(spec, a.generated, a.quiet);
  validation::WorstCaseOptions o;
  o.starts = a.worst_starts;
  o.global_evaluations = a.worst_evaluations * 3 / 4;
  o.local_evaluations = a.worst_evaluations - o.global_evaluations;
  o.jobs = Jobs(a.jobs);
  o.progress = &OnWorst;
  int dummy = 0;
  o.progress_context = a.quiet ? nullptr : &dummy;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<validation::WorstCase> worst =
      validation::SearchWorstCases(spec, *fdi.factory, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::filesystem::create_directories(a.worst_dir);
  SummaryTable t({{"target", SummaryTable::Align::kLeft},
                  {"worst found", SummaryTable::Align::kLeft},
                  {"start"},
                  {"runs"},
                  {"scenario", SummaryTable::Align::kLeft}});
  for (const validation::WorstCase& w : worst) {
    const std::string file = a.worst_dir + "/" + w.scenario.name + ".json";
    plant::WriteScenarioFile(file, w.scenario);
    t.AddRow({w.target, w.Brief(),
              w.target == "fault_free" ? FormatFixedPrintf(w.start_figure, 3)
                                       : FormatShortest(w.start_figure) + " s",
              std::to_string(w.evaluations), file});
  }
  const std::string md = "# Worst cases of `anfis campaign --spec " + SpecArgument(a) +
                         "` (FDI: " + fdi.code + ")\n\n" +
                         t.FormatMarkdown(SummaryTable::MarkdownLayout::kCompact);
  std::printf("%s", md.c_str());
  std::fprintf(stderr, "campaign --worst: %s s\n", FormatFixedPrintf(seconds, 1).c_str());
  if (!a.report.empty()) WriteFileAtomically(a.report, md);
}

void Run(const CampaignArgs& a) {
  const validation::CampaignSpec spec = LoadSpec(a);
  if (a.emit_scenario >= 0) return EmitScenario(spec, a);
  if (a.worst) return Worst(spec, a);
  int shard = 0, shards = 1;
  ParseShard(a.shard, &shard, &shards);
  if (shards > 1 && (!a.report.empty() || !a.html.empty() || !a.junit.empty())) {
    throw Error("--shard",
                "a shard has part of the results: write them with -o and build the "
                "report with `anfis campaign merge`");
  }
  if (shards > 1 && a.results.empty()) throw Error("--shard", "needs -o <results.jsonl>");
  for (const auto& [path, option] : {std::pair{a.results, "-o"},
                                     {a.report, "--report"},
                                     {a.html, "--html"},
                                     {a.junit, "--junit"}}) {
    CheckWritable(path, option);
  }
  if (!a.html.empty() && !GnuplotAvailable()) throw Error("--html", "gnuplot is not installed");
  const CampaignFdi fdi = MakeFdi(spec, a.generated, a.quiet);
  validation::CampaignResults results;
  results.header = Header(spec, SpecArgument(a), fdi.code, shard, shards);

  validation::CampaignRunOptions o;
  o.shard = shard;
  o.shards = shards;
  o.jobs = Jobs(a.jobs);
  const std::size_t total =
      static_cast<std::size_t>((spec.scenario_count() - shard + shards - 1) / shards);
  ProgressOptions po;
  po.mode = DetectProgressMode(stderr, a.quiet);
  po.unit = "scenario";
  po.line_every = std::max<std::size_t>(1, total / 10);
  ProgressReporter progress("campaign", total, po);
  ProgressContext context{&progress};
  o.progress = &OnProgress;
  o.progress_context = &context;
  const auto t0 = std::chrono::steady_clock::now();
  results.records = validation::RunCampaign(spec, *fdi.factory, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.Finish("");
  if (!a.quiet) {
    std::fprintf(stderr, "campaign: %zu scenarios in %s s (%s per second, %d job(s))\n",
                 results.records.size(), FormatFixedPrintf(seconds, 1).c_str(),
                 FormatFixedPrintf(
                     seconds > 0 ? static_cast<double>(results.records.size()) / seconds : 0, 2)
                     .c_str(),
                 o.jobs);
  }
  if (!a.results.empty()) WriteFileAtomically(a.results, validation::CampaignResultsText(results));
  if (shards == 1) WriteReports(spec, results, a);
}

void Merge(const CampaignArgs& a) {
  const validation::CampaignSpec spec = LoadSpec(a);
  for (const auto& [path, option] : {std::pair{a.results, "-o"},
                                     {a.report, "--report"},
                                     {a.html, "--html"},
                                     {a.junit, "--junit"}}) {
    CheckWritable(path, option);
  }
  validation::CampaignResults results = validation::MergeCampaignResults(a.merge_inputs);
  if (results.header.spec_fingerprint != spec.fingerprint) {
    throw Error(a.merge_inputs.front(), "results of another spec than " + a.spec +
                                            " (or of an "
                                            "earlier version of it): not merged");
  }
  if (!a.results.empty()) WriteFileAtomically(a.results, validation::CampaignResultsText(results));
  WriteReports(spec, results, a);
}

void AddReportOptions(CLI::App* cmd, CampaignArgs* a) {
  cmd->add_option("--report", a->report, "write the report as Markdown here");
  cmd->add_option("--html", a->html, "write the report as one HTML file with the plots inline");
  cmd->add_option("--junit", a->junit, "write the criteria as JUnit XML here");
}

}  // namespace

void RegisterCampaign(CLI::App& app) {
  auto a = std::make_shared<CampaignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "campaign", "FDI evaluation campaign: Monte Carlo over faults and operating conditions");
  cmd->add_option("--spec", a->spec, "campaign spec (JSON, anfis.campaign/1)");
  cmd->add_option("--fdi", a->fdi, "FDI configuration (overrides the spec's \"fdi\")");
  cmd->add_option("--models", a->models,
                  "observer models folder (overrides the spec's \"models\")");
  cmd->add_option("-o,--output", a->results,
                  "results (JSON lines), or the scenario file of --emit-scenario");
  AddReportOptions(cmd, a.get());
  cmd->add_option("--shard", a->shard, "run only the scenarios i with i mod N = K (K/N)");
  cmd->add_option("-j,--jobs", a->jobs, "worker threads (default: every core)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--generated", a->generated,
                  "run the code `anfis emit` writes, compiled for this run, instead of the "
                  "interpreter")
      ->check(CLI::IsMember({"double", "float"}));
  cmd->add_option("--emit-scenario", a->emit_scenario, "write scenario i as anfis.scenario/1 (-o)")
      ->check(CLI::Range(0LL, 9007199254740991LL));
  cmd->add_flag("--worst", a->worst, "worst-case search (NLopt) over the continuous parameters");
  cmd->add_option("--worst-dir", a->worst_dir, "--worst: write the worst scenarios here");
  cmd->add_option("--worst-evaluations", a->worst_evaluations,
                  "--worst: runs per start draw and class")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--worst-starts", a->worst_starts, "--worst: start draws per class")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("-q,--quiet", a->quiet, "no progress");

  CLI::App* merge =
      cmd->add_subcommand("merge", "merge the results of a campaign's shards and build its report");
  merge->add_option("--spec", a->spec, "the campaign spec the shards ran")->required();
  merge->add_option("inputs", a->merge_inputs, "results files (JSON lines)")->required();
  merge->add_option("-o,--output", a->results, "write the merged results here");
  AddReportOptions(merge, a.get());
  merge->callback([a]() { Merge(*a); });
  cmd->callback([a, cmd, merge]() {
    if (merge->parsed()) return;
    if (a->spec.empty()) throw Error("campaign", "--spec is required");
    Run(*a);
  });
}

}  // namespace anfis::cli
