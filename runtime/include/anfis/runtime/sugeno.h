// First-order Sugeno inference: the ANFIS forward pass of eqs. (10)-(15), written once for every
// scalar type (float and double in firmware, double in the reference evaluator, ceres::Jet in the
// trainer's automatic differentiation).
//
// For an input vector x of n values (in the units of the signals, e.g. cm and %):
//   scaling    z_i  = (x_i - offset_i) / scale_i                     (part of the model)
//   layer 1    mu_{r,i} = MF_{r,i}(z_i)                              eq. (10), (11) or bell
//   layer 2    w_r  = prod_i mu_{r,i}                                eq. (12), product T-norm
//   layer 3    wbar_r = w_r / sum_k w_k                              eq. (13)
//   layer 4    f_r  = sum_i p_{r,i} z_i + q_r                         eq. (14)
//   layer 5    y    = sum_r wbar_r f_r                               eq. (15)
// Both the MF parameters and the consequents live in the scaled space z: p_{r,i} multiplies z_i,
// not x_i. (A tool without input scaling, e.g. a MATLAB .fis, needs c' = offset + scale c,
// sigma' = a' = scale sigma, p' = p / scale, q' = q - sum_i p_i offset_i / scale_i.)
//
// Numerical safety: layer 2 is computed as l_r = sum_i log mu_{r,i} (membership.h) and layer 3 as
//   wbar_r = exp(l_r - max_k l_k) / sum_k exp(l_k - max_k l_k),
// which equals eq. (13) exactly in real arithmetic. The largest term is exp(0) = 1, so the sum is
// in [1, num_rules]: never 0/0, however far the input is from every MF. Scaled inputs saturate
// at +-InferenceLimits<U>::kInputLimit (~1e154 for double, ~9e18 for float), so every finite input
// gives a finite output unless consequents exceed about 1e150 (float: 1e17) in magnitude, which is
// reported as SugenoStatus::kNonFinite instead of returning inf or NaN.
//
// Rules and MFs. MFs are stored input by input: the MFs of input 0, then of input 1, and so on;
// MF k has kind mf_kinds[k] and parameters mf_params[k * kMembershipParamStride + ...].
//  - Grid partition: input i has mf_counts[i] MFs and num_rules = prod_i mf_counts[i]. Rule r
//    takes MF j_i on input i where (j_0, ..., j_{n-1}) are the mixed-radix digits of r with the
//    LAST input varying fastest: r = ((j_0 m_1 + j_1) m_2 + j_2) ... (MATLAB genfis1's order).
//  - Scatter partition (clustering, Table III's "MFs per input = MFs for output"): every input has
//    num_rules MFs and rule r takes MF r on every input, i.e. MF index i * num_rules + r.
// Consequents: rule r's row is consequents[r * (n + 1) ...] = p_{r,0} ... p_{r,n-1}, q_r.
//
// Memory: the view only points at arrays owned by the caller (constexpr tables in generated code,
// std::vector in core/, jets in the trainer). The caller also owns the workspace of
// SugenoWorkspaceSize(n, num_mfs, num_rules) scalars, laid out as
//   [0, n)                 scaled inputs z
//   [n, n + num_rules)     normalised firing strengths wbar (eq. (13))
//   [n + num_rules, ...)   log-memberships of every MF
// Nothing allocates, throws or prints; functions return a SugenoStatus.
#pragma once

#include <cstddef>
#include <cstdint>

#include "anfis/runtime/membership.h"
#include "anfis/runtime/scalar_part.h"

namespace anfis::runtime {

enum class Partition : unsigned char {
  kGrid = 0,     // rules = every combination of one MF per input
  kScatter = 1,  // rule r has its own MF r on every input
};

enum class SugenoStatus : unsigned char {
  kOk = 0,
  kInvalidModel = 1,    // sizes, pointers or an MF kind inconsistent; outputs untouched
  kNonFiniteInput = 2,  // some x_i is NaN or infinite; outputs untouched
  kNonFinite = 3,       // overflow (parameters beyond the limits above); outputs untouched
};

inline const char* SugenoStatusString(SugenoStatus status) {
  switch (status) {
    case SugenoStatus::kOk:
      return "ok";
    case SugenoStatus::kInvalidModel:
      return "invalid model";
    case SugenoStatus::kNonFiniteInput:
      return "non-finite input";
    case SugenoStatus::kNonFinite:
      return "non-finite result";
  }
  return "unknown status";
}

// A first-order Sugeno model over caller-owned arrays (see the layout above). An aggregate, so
// generated code can write `constexpr SugenoView<float> kModel{...};`.
template <typename T>
struct SugenoView {
  Partition partition;
  std::size_t num_inputs;          // n, 1 ... kMaxSugenoInputs
  std::size_t num_rules;           // >= 1
  const std::size_t* mf_counts;    // grid: [n] MFs per input; scatter: not read (may be null)
  const MembershipKind* mf_kinds;  // [num_mfs]
  const T* mf_params;              // [num_mfs * kMembershipParamStride], in z units
  const T* input_offsets;          // [n], units of x
  const T* input_scales;           // [n], units of x per unit of z, > 0
  const T* consequents;            // [num_rules * (n + 1)]: p_{r,0..n-1}, q_r
};

constexpr std::size_t SugenoConsequentStride(std::size_t num_inputs) { return num_inputs + 1; }

constexpr std::size_t SugenoWorkspaceSize(std::size_t num_inputs, std::size_t num_mfs,
                                          std::size_t num_rules) {
  return num_inputs + num_mfs + num_rules;
}

// Rules of a grid partition with the given MF counts, or 0 when a count is 0 or the product
// overflows.
constexpr std::size_t GridNumRules(const std::size_t* mf_counts, std::size_t num_inputs) {
  std::size_t rules = 1;
  for (std::size_t i = 0; i < num_inputs; ++i) {
    const std::size_t m = mf_counts[i];
    if (m == 0 || rules > SIZE_MAX / m) return 0;
    rules *= m;
  }
  return rules;
}

// The MF (0 ... mf_counts[input] - 1, local to the input) that grid rule `rule` takes on `input`:
// digit `input` of `rule` in the mixed radix mf_counts, last input fastest.
constexpr std::size_t GridRuleMf(const std::size_t* mf_counts, std::size_t num_inputs,
                                 std::size_t rule, std::size_t input) {
  std::size_t rest = rule;
  for (std::size_t i = num_inputs; i-- > input + 1;) rest /= mf_counts[i];
  return rest % mf_counts[input];
}

// Number of MFs the view's arrays hold, or 0 when the structure is invalid.
template <typename T>
constexpr std::size_t SugenoNumMfs(const SugenoView<T>& model) {
  if (model.num_inputs == 0 || model.num_inputs > kMaxSugenoInputs || model.num_rules == 0) {
    return 0;
  }
  if (model.partition == Partition::kScatter) {
    if (model.num_rules > SIZE_MAX / model.num_inputs) return 0;
    return model.num_inputs * model.num_rules;
  }
  if (model.partition != Partition::kGrid || model.mf_counts == nullptr) return 0;
  std::size_t total = 0;
  for (std::size_t i = 0; i < model.num_inputs; ++i) total += model.mf_counts[i];
  return total;
}

// Sizes and pointers only, O(n): what every evaluation checks before it reads an array.
template <typename T>
constexpr SugenoStatus CheckSugenoStructure(const SugenoView<T>& model) {
  if (SugenoNumMfs(model) == 0) return SugenoStatus::kInvalidModel;
  if (model.partition == Partition::kGrid &&
      GridNumRules(model.mf_counts, model.num_inputs) != model.num_rules) {
    return SugenoStatus::kInvalidModel;
  }
  if (model.mf_kinds == nullptr || model.mf_params == nullptr || model.input_offsets == nullptr ||
      model.input_scales == nullptr || model.consequents == nullptr) {
    return SugenoStatus::kInvalidModel;
  }
  return SugenoStatus::kOk;
}

// The structure plus every parameter: known MF kinds, widths and bell slopes > 0, scales > 0, all
// values finite. Firmware calls this once at start-up; host code validates with paths in core/.
template <typename T>
SugenoStatus ValidateSugenoView(const SugenoView<T>& model) {
  using U = ScalarPartType<T>;
  const SugenoStatus structure = CheckSugenoStructure(model);
  if (structure != SugenoStatus::kOk) return structure;
  const std::size_t n = model.num_inputs;
  for (std::size_t i = 0; i < n; ++i) {
    if (!IsFiniteScalar(model.input_offsets[i]) || !IsFiniteScalar(model.input_scales[i]) ||
        !(ScalarPart(model.input_scales[i]) > U(0))) {
      return SugenoStatus::kInvalidModel;
    }
  }
  const std::size_t num_mfs = SugenoNumMfs(model);
  for (std::size_t k = 0; k < num_mfs; ++k) {
    const T* p = model.mf_params + k * kMembershipParamStride;
    const bool bell = model.mf_kinds[k] == MembershipKind::kGeneralizedBell;
    if (model.mf_kinds[k] != MembershipKind::kGaussian && !bell) {
      return SugenoStatus::kInvalidModel;
    }
    if (!IsFiniteScalar(p[kMfCentre]) || !IsFiniteScalar(p[kMfWidth]) ||
        !(ScalarPart(p[kMfWidth]) > U(0))) {
      return SugenoStatus::kInvalidModel;
    }
    if (bell && (!IsFiniteScalar(p[kMfShape]) || !(ScalarPart(p[kMfShape]) > U(0)))) {
      return SugenoStatus::kInvalidModel;
    }
  }
  const std::size_t num_consequents = model.num_rules * SugenoConsequentStride(n);
  for (std::size_t k = 0; k < num_consequents; ++k) {
    if (!IsFiniteScalar(model.consequents[k])) return SugenoStatus::kInvalidModel;
  }
  return SugenoStatus::kOk;
}

// Index (into mf_kinds, and into mf_params in strides) of the MF that `rule` uses on `input`.
// Requires CheckSugenoStructure(model) == kOk.
template <typename T>
constexpr std::size_t SugenoRuleMfIndex(const SugenoView<T>& model, std::size_t rule,
                                        std::size_t input) {
  if (model.partition == Partition::kScatter) return input * model.num_rules + rule;
  std::size_t base = 0;
  for (std::size_t i = 0; i < input; ++i) base += model.mf_counts[i];
  return base + GridRuleMf(model.mf_counts, model.num_inputs, rule, input);
}

// Steps of the forward pass that SugenoFiringStrengths / SugenoEvaluate here and
// SugenoEvaluateFast (sugeno_fast.h) share, so that the two paths cannot drift apart. Each is the
// exact arithmetic both paths had before (same operations, same order), so outputs are unchanged.
namespace sugeno_internal {

// What every evaluation checks before it reads an array: the structure (CheckSugenoStructure),
// then every input x_i finite (kNonFiniteInput otherwise).
template <typename T>
SugenoStatus CheckSugenoCall(const SugenoView<T>& model, const T* x) {
  const SugenoStatus structure = CheckSugenoStructure(model);
  if (structure != SugenoStatus::kOk) return structure;
  for (std::size_t i = 0; i < model.num_inputs; ++i) {
    if (!IsFiniteScalar(x[i])) return SugenoStatus::kNonFiniteInput;
  }
  return SugenoStatus::kOk;
}

// Layer 2, eq. (12) in log space, for grid rule `rule`: l_r = sum_i log mu_{r,i}. log_mu holds
// the log-memberships of all num_mfs MFs in input order; the mixed-radix digits of r are peeled
// last input first, so the terms are added from the last input to the first.
template <typename T>
T GridRuleLogStrength(const std::size_t* mf_counts, std::size_t num_inputs, std::size_t num_mfs,
                      const T* log_mu, std::size_t rule) {
  T l = T(0);
  std::size_t rest = rule;
  std::size_t base = num_mfs;  // one past the MFs of input i
  for (std::size_t i = num_inputs; i-- > 0;) {
    const std::size_t m = mf_counts[i];
    base -= m;
    l += log_mu[base + rest % m];
    rest /= m;
  }
  return l;
}

// Layer 3, eq. (13), up to its division: replaces each log firing strength l_r in wbar (num_rules
// of them) by shifted_exp(l_r - max_k l_k) = w_r / max_k w_k and writes their sum to *sum. The
// largest term is exp(0) = 1, so the sum is in [1, num_rules]; when it is not (overflow, NaN),
// returns kNonFinite and leaves *sum unwritten. shifted_exp is exp, or in the fast path an exp
// that skips arguments whose exp rounds to 0 anyway.
template <typename T, typename ShiftedExp>
SugenoStatus ExpRelativeToLargest(T* wbar, std::size_t num_rules, ShiftedExp shifted_exp, T* sum) {
  using U = ScalarPartType<T>;
  T l_max = wbar[0];
  for (std::size_t r = 1; r < num_rules; ++r) {
    if (ScalarPart(wbar[r]) > ScalarPart(l_max)) l_max = wbar[r];
  }
  T total = T(0);
  for (std::size_t r = 0; r < num_rules; ++r) {
    wbar[r] = shifted_exp(wbar[r] - l_max);
    total += wbar[r];
  }
  if (!IsFiniteScalar(total) || !(ScalarPart(total) >= U(1))) return SugenoStatus::kNonFinite;
  *sum = total;
  return SugenoStatus::kOk;
}

// Layers 4-5, eqs. (14)-(15): y = sum_r wbar_r f_r with f_r = q_r + sum_i p_{r,i} z_i, added rule
// by rule and, within f_r, input by input. Writes y to *output and returns kOk, or returns
// kNonFinite (consequents beyond the limits in the header comment) and leaves *output untouched.
template <typename T>
SugenoStatus WeightedConsequentSum(const SugenoView<T>& model, const T* z, const T* wbar,
                                   T* output) {
  const std::size_t n = model.num_inputs;
  const std::size_t stride = SugenoConsequentStride(n);
  T y = T(0);
  for (std::size_t r = 0; r < model.num_rules; ++r) {
    // Layer 4, eq. (14).
    const T* p = model.consequents + r * stride;
    T f = p[n];
    for (std::size_t i = 0; i < n; ++i) f += p[i] * z[i];
    // Layer 5, eq. (15).
    y += wbar[r] * f;
  }
  if (!IsFiniteScalar(y)) return SugenoStatus::kNonFinite;
  *output = y;
  return SugenoStatus::kOk;
}

}  // namespace sugeno_internal

// Views into a workspace filled by SugenoFiringStrengths or SugenoEvaluate.
template <typename T>
constexpr const T* SugenoScaledInputs(const SugenoView<T>& /*model*/, const T* workspace) {
  return workspace;
}
template <typename T>
constexpr const T* SugenoNormalizedFiringStrengths(const SugenoView<T>& model, const T* workspace) {
  return workspace + model.num_inputs;
}

// Scaling, layers 1-3: writes z and wbar (eq. (13)) into the workspace; the consequents are not
// read, so the trainer may call this before they exist.
template <typename T>
SugenoStatus SugenoFiringStrengths(const SugenoView<T>& model, const T* x, T* workspace) {
  using std::exp;
  using U = ScalarPartType<T>;
  const SugenoStatus checked = sugeno_internal::CheckSugenoCall(model, x);
  if (checked != SugenoStatus::kOk) return checked;
  const std::size_t n = model.num_inputs;
  const std::size_t num_rules = model.num_rules;
  T* z = workspace;
  T* wbar = workspace + n;
  T* log_mu = workspace + n + num_rules;

  // Input scaling; (x - offset) may overflow to +-inf, which the clamp turns into the limit.
  constexpr U kLimit = InferenceLimits<U>::kInputLimit;
  for (std::size_t i = 0; i < n; ++i) {
    z[i] = (x[i] - model.input_offsets[i]) / model.input_scales[i];
    if (ScalarPart(z[i]) > kLimit) z[i] = T(kLimit);
    if (ScalarPart(z[i]) < -kLimit) z[i] = T(-kLimit);
  }

  // Layer 1, eq. (10)-(11): each MF once, on its own input.
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t count =
        model.partition == Partition::kScatter ? num_rules : model.mf_counts[i];
    for (std::size_t j = 0; j < count; ++j, ++k) {
      if (!LogMembership(model.mf_kinds[k], model.mf_params + k * kMembershipParamStride, z[i],
                         &log_mu[k])) {
        return SugenoStatus::kInvalidModel;
      }
    }
  }

  // Layer 2, eq. (12) in log space: l_r = sum_i log mu_{r,i}, kept in the wbar slots for now.
  for (std::size_t r = 0; r < num_rules; ++r) {
    if (model.partition == Partition::kScatter) {
      T l = T(0);
      for (std::size_t i = 0; i < n; ++i) l += log_mu[i * num_rules + r];
      wbar[r] = l;
    } else {
      wbar[r] = sugeno_internal::GridRuleLogStrength(model.mf_counts, n, k, log_mu, r);
    }
  }

  // Layer 3, eq. (13), normalised by the largest firing strength.
  T sum = T(0);
  const SugenoStatus shifted = sugeno_internal::ExpRelativeToLargest(
      wbar, num_rules, [](const T& t) { return exp(t); }, &sum);
  if (shifted != SugenoStatus::kOk) return shifted;
  for (std::size_t r = 0; r < num_rules; ++r) wbar[r] /= sum;
  return SugenoStatus::kOk;
}

// The whole forward pass: writes y (eq. (15)) to *output on success; on any other status *output
// is left as it was (an observer can hold its last estimate). The workspace then also holds z
// and wbar for the caller.
template <typename T>
SugenoStatus SugenoEvaluate(const SugenoView<T>& model, const T* x, T* workspace, T* output) {
  const SugenoStatus status = SugenoFiringStrengths(model, x, workspace);
  if (status != SugenoStatus::kOk) return status;
  return sugeno_internal::WeightedConsequentSum(model, SugenoScaledInputs(model, workspace),
                                                SugenoNormalizedFiringStrengths(model, workspace),
                                                output);
}

// The least-squares regressor row of the consequents for a workspace filled by
// SugenoFiringStrengths: row[r * (n + 1) + i] = wbar_r z_i and row[r * (n + 1) + n] = wbar_r, so
// that y = sum_k row[k] consequents[k] (eqs. (14)-(15)) in exactly the consequent layout.
// `row` holds num_rules * (n + 1) scalars.
template <typename T>
void SugenoConsequentRegressor(const SugenoView<T>& model, const T* workspace, T* row) {
  const std::size_t n = model.num_inputs;
  const std::size_t stride = SugenoConsequentStride(n);
  const T* z = workspace;
  const T* wbar = workspace + n;
  for (std::size_t r = 0; r < model.num_rules; ++r) {
    T* out = row + r * stride;
    for (std::size_t i = 0; i < n; ++i) out[i] = wbar[r] * z[i];
    out[n] = wbar[r];
  }
}

}  // namespace anfis::runtime
