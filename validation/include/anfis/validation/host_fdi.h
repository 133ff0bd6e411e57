// The host interpreter of the FDI (runtime::FdiSystem<double> over the JSON models) as the
// factories the validator and the calibration use (cli/validate.cc, cli/calibrate.cc).
#pragma once

#include <memory>
#include <utility>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/validation/fdi_calibration.h"
#include "anfis/validation/fdi_loop.h"
#include "anfis/validation/fdi_validation.h"

namespace anfis::validation {

// The host interpreter in the loop, owning its tables.
using OwnedHostFdi = OwnedFdiInLoop<HostFdiSystem, double>;

class HostFdiFactory : public LoopFdiFactory, public CalibrationFdiFactory {
 public:
  HostFdiFactory(FdiObserverSet set, const FdiConfig& config)
      : set_(std::move(set)), config_(config) {}
  // Validation: the configuration, with or without the eq. (24) reconfiguration.
  std::unique_ptr<LoopFdi> Make(bool reconfigure) const override {
    return std::make_unique<OwnedHostFdi>(WithReconfiguration(set_.Tables(config_), reconfigure));
  }
  // Calibration: another configuration over the same observers.
  std::unique_ptr<LoopFdi> Make(const FdiConfig& config) const override {
    return std::make_unique<OwnedHostFdi>(set_.Tables(config));
  }

 private:
  FdiObserverSet set_;
  FdiConfig config_;
};

}  // namespace anfis::validation
