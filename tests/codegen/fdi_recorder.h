// Test support for the generated FDI in closed loop (validation/fdi_loop.h): an FDI in the loop
// that records its inputs and, per sample, the decisions and estimates the codegen tests compare,
// with an optional shadow FDI stepped on the very same inputs (its outputs recorded, never used).
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "anfis/runtime/fdi_system.h"
#include "anfis/validation/fdi_loop.h"

namespace anfis::codegen_test {

// What one sample of FdiOutput decided and estimated.
struct FdiSample {
  double x_hat[6];            // cm
  double mmo_estimate[3][4];  // cm
  double u1_cmd_pct, u2_cmd_pct;
  bool f_act, mmo_active, reconfigured, isolate_cv1;
  runtime::ActuatorFault candidate, alarm;
  int failed_sensor;

  static FdiSample Of(const runtime::FdiOutput<double>& o) {
    FdiSample s{};
    for (int i = 0; i < 6; ++i) s.x_hat[i] = o.x_hat[i];
    for (int i = 0; i < 3; ++i) {
      for (int m = 0; m < 4; ++m) s.mmo_estimate[i][m] = o.mmo_estimate[i][m];
    }
    s.u1_cmd_pct = o.u1_cmd_pct;
    s.u2_cmd_pct = o.u2_cmd_pct;
    s.f_act = o.f_act;
    s.mmo_active = o.mmo_active;
    s.reconfigured = o.reconfigured;
    s.isolate_cv1 = o.isolate_cv1;
    s.candidate = o.candidate;
    s.alarm = o.alarm;
    s.failed_sensor = o.failed_sensor;
    return s;
  }
};

class RecordingFdi : public validation::LoopFdi {
 public:
  explicit RecordingFdi(std::unique_ptr<validation::LoopFdi> inner,
                        std::unique_ptr<validation::LoopFdi> shadow = nullptr)
      : inner_(std::move(inner)), shadow_(std::move(shadow)) {}

  bool Init(const double h_cm[3], double u1_pct, double u2_pct) override {
    for (int i = 0; i < 3; ++i) init_h_cm[i] = h_cm[i];
    init_u1_pct = u1_pct;
    init_u2_pct = u2_pct;
    if (shadow_ != nullptr && !shadow_->Init(h_cm, u1_pct, u2_pct)) return false;
    return inner_->Init(h_cm, u1_pct, u2_pct);
  }
  runtime::FdiOutput<double> Step(const runtime::FdiInput<double>& in) override {
    inputs.push_back(in);
    const runtime::FdiOutput<double> out = inner_->Step(in);
    samples.push_back(FdiSample::Of(out));
    if (shadow_ != nullptr) shadow_samples.push_back(FdiSample::Of(shadow_->Step(in)));
    return out;
  }
  double u2_held_pct() const override { return inner_->u2_held_pct(); }

  double init_h_cm[3] = {0, 0, 0};
  double init_u1_pct = 0, init_u2_pct = 0;
  std::vector<runtime::FdiInput<double>> inputs;
  std::vector<FdiSample> samples;         // of the FDI in the loop
  std::vector<FdiSample> shadow_samples;  // of the shadow, on the same inputs

 private:
  std::unique_ptr<validation::LoopFdi> inner_;
  std::unique_ptr<validation::LoopFdi> shadow_;
};

}  // namespace anfis::codegen_test
