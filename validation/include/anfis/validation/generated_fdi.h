// The generated FDI code in a campaign (`anfis campaign --generated double|float`): the code
// `anfis emit` writes for the campaign's models and configuration, compiled for this run the way
// firmware compiles it (-std=c++17 -O2, every warning an error, no exceptions, no RTTI; see
// cmake/AnfisGenerated.cmake), with a small C shim, into a shared object that is loaded with
// dlopen. Each run's FDI is the generated FdiSystem in memory of its own, stepped through the
// shim, so the campaign's figures hold for the firmware code itself.
//
// The compiler is $CXX, else c++; the runtime headers are the source tree's (its path is built
// into the tool), or $ANFIS_RUNTIME_INCLUDE. The work folder (emitted code, shim, object,
// compiler messages) is a fresh folder under $TMPDIR (or /tmp), removed when the factory goes.
// Errors (the emitter, a failing compiler with an excerpt of its messages, dlopen) throw
// anfis::Error before any scenario runs.
#pragma once

#include <memory>
#include <string>

#include "anfis/validation/campaign_run.h"

namespace anfis::validation {

// scalar: "double" or "float". `quiet`: no line about the compilation on stderr.
std::unique_ptr<CampaignFdiFactory> MakeGeneratedCampaignFdi(const std::string& models_dir,
                                                             const std::string& fdi_path,
                                                             const std::string& scalar, bool quiet);

}  // namespace anfis::validation
