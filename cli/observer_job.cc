#include "observer_job.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "anfis/core/util/error.h"

namespace anfis::cli {

void ObserverJobArgs::Add(CLI::App* cmd, const std::string& config_help,
                          const std::string& check_help, bool check_required,
                          const std::string& out_help) {
  cmd->add_option("--config", config, config_help)->capture_default_str();
  cmd->add_option("--log", logs, "training log(s) (CSV)")->required();
  CLI::Option* check = cmd->add_option("--check", check_logs, check_help);
  if (check_required) check->required();
  cmd->add_option("--only", only, "only these observers (comma-separated names)")->delimiter(',');
  cmd->add_option("--out", out, out_help)->capture_default_str();
  cmd->add_option("--threads", threads, "worker threads (the result does not depend on it)")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("-q,--quiet", quiet, "no progress output");
}

bool ObserverJob::Selected(const std::string& name) const {
  return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
}

ObserverJob LoadObserverJob(const ObserverJobArgs& args) {
  ObserverJob job;
  job.specs = LoadObserverSpec(args.config);
  job.only = args.only;
  for (const std::string& name : args.only) {
    if (job.specs.IndexOf(name) < 0)
      throw Error("--only", "no observer \"" + name + "\" in " + args.config);
  }
  if (!std::filesystem::is_directory(args.out)) {
    throw Error("--out", "\"" + args.out + "\" is not a folder");
  }
  job.train_logs = ReadLogs(args.logs);
  job.check_logs = ReadLogs(args.check_logs);
  for (const SourcedLog& l : job.train_logs) CheckSpecAgainstLog(job.specs, l.log, l.source);
  for (const SourcedLog& l : job.check_logs) CheckSpecAgainstLog(job.specs, l.log, l.source);
  return job;
}

}  // namespace anfis::cli
