// The host interpreter of the FDI (runtime::FdiSystem<double> over the JSON models) as the
// factories the validator and the calibration use (cli/validate.cc, cli/calibrate.cc).
#pragma once

#include <memory>
#include <utility>

#include "anfis/core/fdi/fdi_config.h"
#include "anfis/core/fdi/fdi_observers.h"
#include "anfis/validation/campaign_run.h"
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

// Campaigns: the configuration with u2 held at each run's value.
class HostCampaignFdi : public CampaignFdiFactory {
 public:
  HostCampaignFdi(FdiObserverSet set, const FdiConfig& config)
      : set_(std::move(set)), config_(config), tables_(set_.Tables(config_)) {}
  std::unique_ptr<LoopFdi> Make(double u2_held_pct) const override {
    runtime::FdiTables<double> t = tables_;
    t.params.u2_held_pct = u2_held_pct;
    return std::make_unique<OwnedHostFdi>(t);
  }
  const runtime::FdiParameters<double>& params() const override { return config_.params; }

 private:
  FdiObserverSet set_;
  FdiConfig config_;
  runtime::FdiTables<double> tables_;  // point into set_
};

}  // namespace anfis::validation
