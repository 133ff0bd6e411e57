// The firmware fast path of the ANFIS forward pass, eqs. (10)-(15), for models whose MFs are all
// Gaussian (eq. (11)): the same inference as SugenoEvaluate (sugeno.h), with the divisions taken
// out of the per-sample work. The caller precomputes, once, the reciprocals
//   inv_scales[i] = 1 / input_scales[i]       (units of z per unit of x)
//   inv_widths[k] = 1 / sigma_k               (MF k in sugeno.h's MF order, z units^-1)
// and each evaluation computes
//   z_i = (x_i - offset_i) * inv_scales[i]                         (scaling)
//   log mu_k = -0.5 ((z_i - c_k) * inv_widths[k])^2                Eq. (11), in log space
//   wbar_r = exp(l_r - max l) * (1 / sum_k exp(l_k - max l))       Eq. (13), one division
// and y = sum_r wbar_r f_r, Eqs. (14)-(15). In real arithmetic this is SugenoEvaluate exactly;
// in floating point it differs by the rounding of the reciprocals (a few ulp of every scaled
// distance), which tests/runtime/sugeno_fast_test.cc bounds on the committed observers.
//
// The safety of sugeno.h is kept step for step: the same input clamp (InferenceLimits::
// kInputLimit), the same floor of every log-membership (kLogFloor), the same normalisation by the
// largest firing strength (the sum is in [1, num_rules]), and the same statuses: every finite
// input gives a finite output or SugenoStatus::kNonFinite, never inf or NaN. That needs every
// reciprocal finite and > 0, which SugenoReciprocalsMatch checks; a model with a width or scale
// whose reciprocal is not a normal number (e.g. a denormal sigma), or with a bell MF, has no
// reciprocals (ComputeSugenoReciprocals returns false) and stays on SugenoEvaluate. The steps
// that do not involve a reciprocal are sugeno.h's own (namespace sugeno_internal): the checks of
// the call, the grid rules' sums of eq. (12), the exps and sum of eq. (13) and eqs. (14)-(15).
//
// The trainer does not use this file: its models are fitted, and checked byte for byte in CI,
// with sugeno.h alone. Memory: the reciprocals belong to the caller (constexpr tables in generated
// code, std::vector in core/), the workspace too (SugenoWorkspaceSize scalars, as for
// SugenoEvaluate: z, then wbar, then scratch). Instantiated for float and double. No heap, no
// exceptions, bounded loops.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "anfis/runtime/membership.h"
#include "anfis/runtime/scalar_math.h"
#include "anfis/runtime/sugeno.h"

namespace anfis::runtime {

// Precomputed reciprocals of one SugenoView; both null means "none" (use SugenoEvaluate).
template <typename T>
struct SugenoReciprocals {
  const T* inv_scales;  // [num_inputs]: 1 / input_scales[i]
  const T* inv_widths;  // [num_mfs]: 1 / mf_params[k * kMembershipParamStride + kMfWidth]
};

// True when `inverse` is a usable reciprocal of `value`: both normal and positive, and
// inverse * value within 4 epsilon of 1. That admits the correctly rounded 1 / value of T and the
// nearest float of a double's reciprocal (generated float tables), and refuses a table whose
// reciprocals belong to another model.
template <typename T>
inline bool IsReciprocalOf(T inverse, T value) {
  static_assert(std::is_floating_point<T>::value, "float or double");
  constexpr T kMin = std::numeric_limits<T>::min();  // smallest normal
  constexpr T kTolerance = T(4) * std::numeric_limits<T>::epsilon();
  if (!IsFinite(inverse) || !IsFinite(value) || !(inverse >= kMin) || !(value >= kMin)) {
    return false;
  }
  const T error = inverse * value - T(1);
  return error <= kTolerance && -error <= kTolerance;
}

// Writes the reciprocals of `model` (inv_scales[num_inputs], inv_widths[SugenoNumMfs(model)],
// each T(1) / value) and returns true when the fast path applies: the view is valid, every MF is
// Gaussian and every reciprocal IsReciprocalOf its value. On false the arrays hold no meaning.
template <typename T>
bool ComputeSugenoReciprocals(const SugenoView<T>& model, T* inv_scales, T* inv_widths) {
  if (ValidateSugenoView(model) != SugenoStatus::kOk || inv_scales == nullptr ||
      inv_widths == nullptr) {
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < model.num_inputs; ++i) {
    inv_scales[i] = T(1) / model.input_scales[i];
    ok = ok && IsReciprocalOf(inv_scales[i], model.input_scales[i]);
  }
  const std::size_t num_mfs = SugenoNumMfs(model);
  for (std::size_t k = 0; k < num_mfs; ++k) {
    const T width = model.mf_params[k * kMembershipParamStride + kMfWidth];
    inv_widths[k] = T(1) / width;
    ok = ok && model.mf_kinds[k] == MembershipKind::kGaussian &&
         IsReciprocalOf(inv_widths[k], width);
  }
  return ok;
}

// The check the fast path relies on, made once (DedicatedObserver::Bind): a valid view, every MF
// Gaussian, both arrays present and every entry IsReciprocalOf its scale or width.
template <typename T>
bool SugenoReciprocalsMatch(const SugenoView<T>& model, const SugenoReciprocals<T>& rec) {
  if (ValidateSugenoView(model) != SugenoStatus::kOk || rec.inv_scales == nullptr ||
      rec.inv_widths == nullptr) {
    return false;
  }
  for (std::size_t i = 0; i < model.num_inputs; ++i) {
    if (!IsReciprocalOf(rec.inv_scales[i], model.input_scales[i])) return false;
  }
  const std::size_t num_mfs = SugenoNumMfs(model);
  for (std::size_t k = 0; k < num_mfs; ++k) {
    if (model.mf_kinds[k] != MembershipKind::kGaussian ||
        !IsReciprocalOf(rec.inv_widths[k],
                        model.mf_params[k * kMembershipParamStride + kMfWidth])) {
      return false;
    }
  }
  return true;
}

namespace sugeno_fast_internal {

// Below this argument exp() rounds to +0 in T (ln of half the smallest denormal is -745.13 for
// double, -103.97 for float), so skipping the call gives the same bits without the libm underflow
// path (errno), which rules far from the input take every sample.
template <typename T>
constexpr T kExpZeroBelow = sizeof(T) >= sizeof(double) ? T(-746) : T(-104);

// Eq. (11) in log space with the width's reciprocal, floored as GaussianLogMembership is.
template <typename T>
inline T GaussianLogMembershipInv(T z, T centre, T inv_width) {
  const T d = (z - centre) * inv_width;
  const T log_mu = T(-0.5) * d * d;
  // d * d overflows to inf far out (or with a huge reciprocal); the floor keeps the sum finite.
  return log_mu >= -InferenceLimits<T>::kLogFloor ? log_mu : -InferenceLimits<T>::kLogFloor;
}

}  // namespace sugeno_fast_internal

// Eqs. (10)-(15) with the reciprocals: writes y to *output and returns kOk, or returns another
// status and leaves *output untouched (as SugenoEvaluate does). The workspace then holds z and
// wbar at SugenoScaledInputs / SugenoNormalizedFiringStrengths. Requires
// SugenoReciprocalsMatch(model, rec), checked once by the caller: MF kinds are not read here (a
// bell MF would be taken as a Gaussian of width a; the output would still be finite). Sizes and
// pointers are checked every call, as SugenoEvaluate does.
template <typename T>
SugenoStatus SugenoEvaluateFast(const SugenoView<T>& model, const SugenoReciprocals<T>& rec,
                                const T* x, T* workspace, T* output) {
  using std::exp;
  using sugeno_fast_internal::GaussianLogMembershipInv;
  static_assert(std::is_floating_point<T>::value, "float or double");
  if (rec.inv_scales == nullptr || rec.inv_widths == nullptr) return SugenoStatus::kInvalidModel;
  const SugenoStatus checked = sugeno_internal::CheckSugenoCall(model, x);
  if (checked != SugenoStatus::kOk) return checked;
  const std::size_t n = model.num_inputs;
  const std::size_t num_rules = model.num_rules;
  T* z = workspace;
  T* wbar = workspace + n;
  T* log_mu = workspace + n + num_rules;  // grid partition only

  // Scaling; (x - offset) may overflow to +-inf (times a positive reciprocal: still +-inf, never
  // NaN), which the clamp turns into the limit.
  constexpr T kLimit = InferenceLimits<T>::kInputLimit;
  for (std::size_t i = 0; i < n; ++i) {
    T v = (x[i] - model.input_offsets[i]) * rec.inv_scales[i];
    if (v > kLimit) v = kLimit;
    if (v < -kLimit) v = -kLimit;
    z[i] = v;
  }

  // Layers 1-2, eqs. (11)-(12) in log space: l_r = sum_i log mu_{r,i}, summed in input order as
  // SugenoFiringStrengths does, kept in the wbar slots for now.
  const T* params = model.mf_params;
  if (model.partition == Partition::kScatter) {
    // Rule r owns MF i * num_rules + r on every input: one pass per rule, no log-mu array.
    for (std::size_t r = 0; r < num_rules; ++r) {
      T l = T(0);
      for (std::size_t i = 0, k = r; i < n; ++i, k += num_rules) {
        l += GaussianLogMembershipInv(z[i], params[k * kMembershipParamStride + kMfCentre],
                                      rec.inv_widths[k]);
      }
      wbar[r] = l;
    }
  } else {
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < model.mf_counts[i]; ++j, ++k) {
        log_mu[k] = GaussianLogMembershipInv(z[i], params[k * kMembershipParamStride + kMfCentre],
                                             rec.inv_widths[k]);
      }
    }
    for (std::size_t r = 0; r < num_rules; ++r) {
      wbar[r] = sugeno_internal::GridRuleLogStrength(model.mf_counts, n, k, log_mu, r);
    }
  }

  // Layer 3, Eq. (13), normalised by the largest firing strength (as in SugenoFiringStrengths),
  // with one division: exp is skipped where it would round to 0 anyway.
  T sum = T(0);
  const SugenoStatus shifted = sugeno_internal::ExpRelativeToLargest(
      wbar, num_rules,
      [](T t) { return t < sugeno_fast_internal::kExpZeroBelow<T> ? T(0) : exp(t); }, &sum);
  if (shifted != SugenoStatus::kOk) return shifted;
  const T inv_sum = T(1) / sum;
  for (std::size_t r = 0; r < num_rules; ++r) wbar[r] *= inv_sum;

  // Layers 4-5, eqs. (14)-(15), as in SugenoEvaluate.
  return sugeno_internal::WeightedConsequentSum(model, z, wbar, output);
}

}  // namespace anfis::runtime
