// The host interpreter of the FDI (runtime::FdiSystem<double> over the JSON models) as the
// factories the validator and the calibration use (cli/validate.cc, cli/calibrate.cc).
#pragma once

#include <memory>
#include <utility>

#include "anfis/core/fdi_config.h"
#include "anfis/core/fdi_observers.h"
#include "anfis/plant/fdi_calibration.h"
#include "anfis/plant/fdi_loop.h"
#include "anfis/plant/fdi_validation.h"

namespace anfis::cli {

// An FDI in the loop that owns its tables.
class OwnedHostFdi : public plant::LoopFdi {
 public:
  explicit OwnedHostFdi(const runtime::FdiTables<double>& tables)
      : tables_(tables), inner_(&tables_) {}
  bool Init(const double h_cm[3], double u1_pct, double u2_pct) override {
    return inner_.Init(h_cm, u1_pct, u2_pct);
  }
  runtime::FdiOutput<double> Step(const runtime::FdiInput<double>& in) override {
    return inner_.Step(in);
  }
  double u2_held_pct() const override { return inner_.u2_held_pct(); }

 private:
  runtime::FdiTables<double> tables_;
  plant::FdiInLoop<HostFdiSystem, double> inner_;
};

class HostFdiFactory : public plant::LoopFdiFactory, public plant::CalibrationFdiFactory {
 public:
  HostFdiFactory(FdiObserverSet set, const FdiConfig& config)
      : set_(std::move(set)), config_(config) {}
  // Validation: the configuration, with or without the eq. (24) reconfiguration.
  std::unique_ptr<plant::LoopFdi> Make(bool reconfigure) const override {
    runtime::FdiTables<double> t = set_.Tables(config_);
    t.params.reconfigure_on_alarm = t.params.reconfigure_on_alarm && reconfigure;
    return std::make_unique<OwnedHostFdi>(t);
  }
  // Calibration: another configuration over the same observers.
  std::unique_ptr<plant::LoopFdi> Make(const FdiConfig& config) const override {
    return std::make_unique<OwnedHostFdi>(set_.Tables(config));
  }

 private:
  FdiObserverSet set_;
  FdiConfig config_;
};

}  // namespace anfis::cli
