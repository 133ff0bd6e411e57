// anfis: rig data -> trained ANFIS observers -> firmware fault-detection code.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "accept_command.h"
#include "anfis/core/util/error.h"
#include "anfis/core/util/version.h"
#include "calibrate_command.h"
#include "campaign_command.h"
#include "command.h"
#include "emit_command.h"
#include "eval_command.h"
#include "exchange_command.h"
#include "fit_command.h"
#include "plot_command.h"
#include "search_command.h"
#include "train_command.h"
#include "validate_command.h"

namespace anfis::cli {

void PlantOption::Add(CLI::App& cmd) {
  cmd.add_option("--plant", path, "plant parameter file (JSON)")->capture_default_str();
}

}  // namespace anfis::cli

int main(int argc, char** argv) {
  CLI::App app{"anfis: ANFIS observers and fault detection for the three-tank level process"};
  app.set_version_flag("--version", std::string("anfis ") + anfis::Version());
  app.require_subcommand(1);
  anfis::cli::RegisterSteadyState(app);
  anfis::cli::RegisterLinearize(app);
  anfis::cli::RegisterSimulate(app);
  anfis::cli::RegisterExcite(app);
  anfis::cli::RegisterPlot(app);
  anfis::cli::RegisterFit(app);
  anfis::cli::RegisterTrain(app);
  anfis::cli::RegisterSearch(app);
  anfis::cli::RegisterEval(app);
  anfis::cli::RegisterAccept(app);
  anfis::cli::RegisterValidate(app);
  anfis::cli::RegisterCampaign(app);
  anfis::cli::RegisterEmit(app);
  anfis::cli::RegisterCalibrate(app);
  anfis::cli::RegisterExport(app);
  anfis::cli::RegisterImport(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const anfis::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
