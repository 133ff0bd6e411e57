// anfis campaign: the FDI evaluation campaign and its merge (cli/campaign.cc).
#pragma once

#include <CLI/CLI.hpp>

namespace anfis::cli {

void RegisterCampaign(CLI::App& app);

}  // namespace anfis::cli
