// Exact derivatives of the Sugeno output y (sugeno.h, eqs. (10)-(15)) with respect to every MF
// parameter (Gaussian c, sigma; bell c, a, b) and every consequent, for grid and scatter
// partitions: the analytic Jacobian row the trainer's Levenberg-Marquardt step needs, at the cost
// of about two forward passes instead of one jet pass per 8 parameters.
//
// Derivation. With l_r = sum_i log mu_{r,i} (eq. (12) in log space) and wbar_r = e^{l_r} /
// sum_k e^{l_k} (eq. (13)), for any parameter theta
//   d wbar_r / d theta = wbar_r (d l_r / d theta - sum_k wbar_k d l_k / d theta)     eq. (13)'
// and with f_r = sum_i p_{r,i} z_i + q_r (eq. (14)) and y = sum_r wbar_r f_r (eq. (15)):
//   dy / d theta = sum_r wbar_r (f_r - y) d l_r / d theta                           eq. (15)'
// A premise parameter theta of MF k (MF j on input i) enters l_r only through log mu_k, and only
// for the rules r that use MF k, so
//   dy / d theta = [sum_{r uses k} wbar_r (f_r - y)] d log mu_k(z_i) / d theta.
// Since sum_r wbar_r (f_r - y) = 0 and every rule uses exactly one MF per input, the bracket of
// an MF of the strongest rule equals minus the sum of the brackets of the other MFs on its input;
// that form is used for those MFs (no cancellation in f_r - y when one rule dominates).
// The consequents enter linearly (eqs. (14)-(15)): dy / d p_{r,i} = wbar_r z_i,
// dy / d q_r = wbar_r, the regressor row of SugenoConsequentRegressor.
// The shift by max_k l_k in sugeno.h cancels in eq. (13)' exactly, so it has no derivative.
//
// Log-membership derivatives, d = (z - c) / width:
//   Gaussian (eq. (11)), log mu = -d^2 / 2:
//     d/dc = d / sigma,   d/dsigma = d^2 / sigma
//   bell, log mu = -softplus(t), t = 2 b log|d|, s = sigmoid(t) = |d|^(2b) / (1 + |d|^(2b)):
//     d/dc = 2 b s / (a d),   d/da = 2 b s / a,   d/db = -2 s log|d|
// Clamps (membership.h, sugeno.h): wherever the forward pass replaces a quantity by a constant,
// the derivative of that quantity is 0, exactly as a ceres::Jet through the same code gets it.
//  - A log-membership below -kLogFloor (or non-finite, e.g. d^2 overflowing far out) is replaced
//    by -kLogFloor: all its parameter derivatives are 0. The test is made on the same expression,
//    rounded the same way, as the forward pass.
//  - The bell at its peak (d == 0 exactly) returns the constant 0: derivatives 0 (the true ones
//    for b > 1/2; for b <= 1/2 the bell has a cusp there and no derivative exists).
//  - A scaled input clamped to +-kInputLimit is a constant of the parameters anyway; it only
//    makes d so large that the floor above applies to Gaussians.
//
// Output layout: premise_gradient[k * kMembershipParamStride + s] = dy / d mf_params[k * stride
// + s], the very layout of SugenoView::mf_params (slot kMfShape of a Gaussian is 0), and, when
// requested, consequent_gradient[r * (n + 1) + i] = dy / d consequents[...] in the consequent
// layout.
//
// Memory: the caller owns every array; the workspace holds SugenoGradientWorkspaceSize(n, num_mfs,
// num_rules) scalars: the forward-pass workspace of sugeno.h (z, wbar, log mu) followed by one
// scalar per MF. Templated on the scalar (float, double); no heap, no exceptions, no printing.
#pragma once

#include <cmath>
#include <cstddef>

#include "anfis/runtime/membership.h"
#include "anfis/runtime/scalar_part.h"
#include "anfis/runtime/sugeno.h"

namespace anfis::runtime {

constexpr std::size_t SugenoGradientWorkspaceSize(std::size_t num_inputs, std::size_t num_mfs,
                                                  std::size_t num_rules) {
  return SugenoWorkspaceSize(num_inputs, num_mfs, num_rules) + num_mfs;
}

// d log mu / d (c, sigma) of the Gaussian of eq. (11) into grad[kMfCentre], grad[kMfWidth];
// grad[kMfShape] = 0. Zero where GaussianLogMembership floors.
template <typename T>
inline void GaussianLogMembershipGradient(const T& z, const T& c, const T& sigma, T* grad) {
  using U = ScalarPartType<T>;
  // The forward pass's own expression, so that the floor decision is identical.
  const T d = (z - c) / sigma;
  const T log_mu = T(-0.5) * d * d;
  grad[kMfShape] = T(0);
  if (!(ScalarPart(log_mu) >= -InferenceLimits<U>::kLogFloor)) {
    grad[kMfCentre] = T(0);
    grad[kMfWidth] = T(0);
    return;
  }
  grad[kMfCentre] = d / sigma;
  grad[kMfWidth] = d * d / sigma;
}

// d log mu / d (c, a, b) of the generalized bell into grad[kMfCentre], grad[kMfWidth],
// grad[kMfShape]. Zero at the peak and where BellLogMembership floors.
template <typename T>
inline void BellLogMembershipGradient(const T& z, const T& a, const T& b, const T& c, T* grad) {
  using std::exp;
  using std::log;
  using std::log1p;
  using U = ScalarPartType<T>;
  const T d = (z - c) / a;
  grad[kMfCentre] = T(0);
  grad[kMfWidth] = T(0);
  grad[kMfShape] = T(0);
  if (ScalarPart(d) == U(0)) return;
  const T abs_d = ScalarPart(d) < U(0) ? -d : d;
  const T log_abs_d = log(abs_d);
  const T t = T(2) * b * log_abs_d;
  // The forward pass's softplus, for its floor decision, and the sigmoid in the matching form
  // that cannot overflow: s = e^t / (1 + e^t) for t <= 0, 1 / (1 + e^-t) for t > 0.
  T log_mu;
  T s;
  if (ScalarPart(t) <= U(0)) {
    const T e = exp(t);
    log_mu = -log1p(e);
    s = e / (T(1) + e);
  } else {
    const T e = exp(-t);
    log_mu = -(t + log1p(e));
    s = T(1) / (T(1) + e);
  }
  if (!(ScalarPart(log_mu) >= -InferenceLimits<U>::kLogFloor)) return;
  const T two_b_s_over_a = T(2) * b * s / a;
  grad[kMfCentre] = two_b_s_over_a / d;
  grad[kMfWidth] = two_b_s_over_a;
  grad[kMfShape] = T(-2) * s * log_abs_d;
}

// d log mu / d params of an MF of the given kind, kMembershipParamStride values in the parameter
// layout of membership.h. False (nothing written) for an unknown kind.
template <typename T>
inline bool LogMembershipGradient(MembershipKind kind, const T* params, const T& z, T* grad) {
  switch (kind) {
    case MembershipKind::kGaussian:
      GaussianLogMembershipGradient(z, params[kMfCentre], params[kMfWidth], grad);
      return true;
    case MembershipKind::kGeneralizedBell:
      BellLogMembershipGradient(z, params[kMfWidth], params[kMfShape], params[kMfCentre], grad);
      return true;
  }
  return false;
}

// The forward pass (SugenoEvaluate) plus dy / d mf_params into premise_gradient
// [num_mfs * kMembershipParamStride] and, when consequent_gradient is not null, dy / d
// consequents into it [num_rules * (n + 1)]. *output and the first SugenoWorkspaceSize scalars
// of the workspace are as after SugenoEvaluate (bit-identical y); on any status other than kOk
// nothing but the workspace is written (the forward pass has rejected every MF kind the gradient
// does not know before any gradient is written). A finite y with parameters near the limits can
// still give an infinite derivative (e.g. d^2 / sigma just above the floor), as a jet would.
template <typename T>
SugenoStatus SugenoEvaluateWithGradient(const SugenoView<T>& model, const T* x, T* workspace,
                                        T* output, T* premise_gradient, T* consequent_gradient) {
  T y = T(0);
  const SugenoStatus status = SugenoEvaluate(model, x, workspace, &y);
  if (status != SugenoStatus::kOk) return status;
  const std::size_t n = model.num_inputs;
  const std::size_t num_rules = model.num_rules;
  const std::size_t num_mfs = SugenoNumMfs(model);
  const std::size_t stride = SugenoConsequentStride(n);
  const T* z = workspace;
  const T* wbar = workspace + n;
  T* mf_weight = workspace + SugenoWorkspaceSize(n, num_mfs, num_rules);

  // g_k = sum_{r uses k} wbar_r (f_r - y), the bracket of eq. (15)'.
  for (std::size_t k = 0; k < num_mfs; ++k) mf_weight[k] = T(0);
  for (std::size_t r = 0; r < num_rules; ++r) {
    const T* p = model.consequents + r * stride;
    T f = p[n];  // eq. (14), as SugenoEvaluate forms it
    for (std::size_t i = 0; i < n; ++i) f += p[i] * z[i];
    const T weight = wbar[r] * (f - y);
    if (model.partition == Partition::kScatter) {
      for (std::size_t i = 0; i < n; ++i) mf_weight[i * num_rules + r] += weight;
    } else {
      std::size_t rest = r;
      std::size_t base = num_mfs;  // one past the MFs of input i
      for (std::size_t i = n; i-- > 0;) {
        const std::size_t m = model.mf_counts[i];
        base -= m;
        mf_weight[base + rest % m] += weight;
        rest /= m;
      }
    }
  }

  // Reference rule: eq. (15)' holds with d l_r replaced by d l_r - d l_ref for any rule ref,
  // because sum_r wbar_r (f_r - y) = 0. Taking ref = the strongest rule (as the shift by max l of
  // sugeno.h does) gives the MFs of that rule the weight -sum over the OTHER MFs of their input,
  // which is free of the cancellation in f_ref - y: when one rule dominates, its MFs get exactly 0
  // (as a jet does) instead of rounding noise times a huge d log mu far out.
  std::size_t ref = 0;
  for (std::size_t r = 1; r < num_rules; ++r) {
    if (ScalarPart(wbar[r]) > ScalarPart(wbar[ref])) ref = r;
  }
  {
    std::size_t base = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t count =
          model.partition == Partition::kScatter ? num_rules : model.mf_counts[i];
      const std::size_t own =
          model.partition == Partition::kScatter ? ref : GridRuleMf(model.mf_counts, n, ref, i);
      T others = T(0);
      for (std::size_t j = 0; j < count; ++j) {
        if (j != own) others += mf_weight[base + j];
      }
      mf_weight[base + own] = -others;
      base += count;
    }
  }

  // Chain rule through layer 1, MF by MF on its own input.
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t count =
        model.partition == Partition::kScatter ? num_rules : model.mf_counts[i];
    for (std::size_t j = 0; j < count; ++j, ++k) {
      T* grad = premise_gradient + k * kMembershipParamStride;
      if (!LogMembershipGradient(model.mf_kinds[k], model.mf_params + k * kMembershipParamStride,
                                 z[i], grad)) {
        return SugenoStatus::kInvalidModel;  // unreachable: SugenoEvaluate checked every kind
      }
      for (std::size_t s = 0; s < kMembershipParamStride; ++s) grad[s] *= mf_weight[k];
    }
  }
  if (consequent_gradient != nullptr)
    SugenoConsequentRegressor(model, workspace, consequent_gradient);
  *output = y;
  return SugenoStatus::kOk;
}

}  // namespace anfis::runtime
