// The nonlinear half of hybrid learning (paper section IV): the premise parameters (MF centres,
// widths and bell slopes, in the scaled input space z) with the consequents held fixed.
//
// Premise vector layout: for every MF in model order (sugeno.h: input by input), its centre c and
// width (sigma of eq. (11), or bell a), then for a bell its slope b. Derivatives are exact, by
// one of two methods (PremiseJacobian): kAnalytic, the closed form of runtime/sugeno_gradient.h
// (eqs. (13)'-(15)', built on the forward pass's own workspace), or kAutodiff, the forward pass
// runtime::SugenoEvaluate instantiated with ceres::Jet (inside trainer/src). Both differentiate
// the very formula the firmware runs, clamps and floors included, and agree to ~1e-10.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "anfis/core/model/anfis_model.h"
#include "anfis/trainer/dataset.h"
#include "anfis/trainer/hybrid_trainer.h"

namespace anfis::trainer {

// The mf_params() indices of the premise vector's entries, in its order.
std::vector<size_t> PremiseSlots(const AnfisModel& model);
std::vector<double> GetPremiseParameters(const AnfisModel& model);
void SetPremiseParameters(const std::vector<double>& premise, AnfisModel* model);
// Per-entry lower bounds: -infinity for centres, min_width for widths, min_bell_shape for slopes.
std::vector<double> PremiseLowerBounds(const AnfisModel& model, double min_width,
                                       double min_bell_shape);

// Residuals y_hat(x_k) - y_k of every sample and their premise Jacobian (N x P, row-major,
// columns in premise vector order) by `method`, rows in fixed blocks over num_threads threads
// (bit-identical for any num_threads). Throws Error when the forward pass fails on a sample.
void EvaluatePremiseJacobian(const AnfisModel& model, const Dataset& data, PremiseJacobian method,
                             int num_threads, size_t block_rows, Eigen::VectorXd* residuals,
                             RowMatrix* jacobian);

// Gradient of L = 0.5 sum_k (y_hat(x_k) - y_k)^2 with respect to the premise vector, by `method`,
// accumulated in fixed blocks (bit-identical for any num_threads). Sets *loss to L when not
// null. Throws Error when the forward pass fails on a sample.
std::vector<double> PremiseLossGradient(const AnfisModel& model, const Dataset& data,
                                        int num_threads = 1, size_t block_rows = 2048,
                                        double* loss = nullptr,
                                        PremiseJacobian method = PremiseJacobian::kAnalytic);

struct PremiseStepSummary {
  bool success = false;       // false: *model is unchanged and `message` says why
  bool changed = false;       // some premise parameter changed
  int iterations = 0;         // optimizer iterations taken
  double initial_loss = 0.0;  // L before the step
  double final_loss = 0.0;    // L after the step (consequents unchanged)
  std::string message;
};

// options.ceres_iterations_per_step Levenberg-Marquardt iterations (Ceres) on the premise (and
// the consequents when options.ceres_joint_consequents), with widths and slopes bounded below; the
// model is only updated when Ceres reports a usable result. `trust_region_radius`, when not
// null, carries the LM radius from one call to the next (0 or less: start from
// options.ceres_initial_trust_region), so that repeated steps continue one LM run.
PremiseStepSummary CeresPremiseStep(const Dataset& data, const TrainOptions& options,
                                    AnfisModel* model, double* trust_region_radius = nullptr);

// One step of Jang's normalised gradient descent, theta -= step g / ||g||, projected onto the
// lower bounds. `step` is in z units.
PremiseStepSummary JangPremiseStep(const Dataset& data, double step, const TrainOptions& options,
                                   AnfisModel* model);

}  // namespace anfis::trainer
