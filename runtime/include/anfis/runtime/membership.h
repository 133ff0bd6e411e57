// Layer 1 of ANFIS (eq. (10)): input membership functions, evaluated as log-memberships.
//
// The forward pass multiplies memberships (eq. (12)); a product of Gaussians underflows to 0 for
// inputs a few dozen widths away, after which the normalisation of eq. (13) is 0/0. Working with
// log mu turns the product into a sum that never underflows. Every function here returns
// log mu in [-InferenceLimits<U>::kLogFloor, 0], a finite number for every finite argument, so
// that a sum over up to kMaxSugenoInputs inputs is still finite.
//
// Parameters of one MF are kMembershipParamStride consecutive scalars, in the units of the
// scaled input z (see sugeno.h):
//   slot kMfCentre: centre c (both kinds)
//   slot kMfWidth:  Gaussian sigma (eq. (11)) or bell half-width a, > 0
//   slot kMfShape:  bell slope b > 0; not read for a Gaussian (store 0)
//
// Templated on the scalar T (float, double, ceres::Jet<double, N>); uses only +, -, *, /, exp,
// log, log1p and comparisons of value parts. No heap, no exceptions.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "anfis/runtime/scalar_part.h"

namespace anfis::runtime {

enum class MembershipKind : unsigned char {
  kGaussian = 0,         // eq. (11): mu = exp(-0.5 ((z - c) / sigma)^2)
  kGeneralizedBell = 1,  // mu = 1 / (1 + |(z - c) / a|^(2 b)) (Jang's gbellmf)
};

constexpr std::size_t kMembershipParamStride = 3;
constexpr std::size_t kMfCentre = 0;
constexpr std::size_t kMfWidth = 1;
constexpr std::size_t kMfShape = 2;

// The most inputs one rule may have. It bounds a rule's log firing strength (a sum of one
// log-membership per input) away from overflow; see kLogFloor.
constexpr std::size_t kMaxSugenoInputs = 64;

// Saturation points of the forward pass for the floating-point type U underneath T.
template <typename U>
struct InferenceLimits {
  // Lowest log-membership: max/128, so that the sum over kMaxSugenoInputs = 64 inputs stays above
  // -max/2 and the difference of two such sums cannot overflow. A membership this small is 0 in
  // any floating-point format; the floor only decides ties among rules that are all that far.
  static constexpr U kLogFloor = std::numeric_limits<U>::max() / U(128);
  // Largest |z| of a scaled input: about sqrt(max) (2^511, 2^63 for float), far beyond any
  // operating range, small enough that a consequent (eq. (14)) over 64 inputs stays finite for
  // coefficients up to about 1e150 (float: 1e17).
  static constexpr U kInputLimit = U(sizeof(U) >= sizeof(double) ? 0x1p511 : 0x1p63);
};

// log mu of the Gaussian of eq. (11).
template <typename T>
inline T GaussianLogMembership(const T& z, const T& c, const T& sigma) {
  using U = ScalarPartType<T>;
  const T d = (z - c) / sigma;
  const T log_mu = T(-0.5) * d * d;
  // d * d may overflow to inf far out; the floor keeps the value (and its jet) finite.
  if (!(ScalarPart(log_mu) >= -InferenceLimits<U>::kLogFloor)) {
    return T(-InferenceLimits<U>::kLogFloor);
  }
  return log_mu;
}

// log mu of the generalized bell: -log(1 + |d|^(2b)) with d = (z - c) / a, evaluated through
// t = 2 b log|d| so that |d|^(2b) is never formed when it would overflow.
template <typename T>
inline T BellLogMembership(const T& z, const T& a, const T& b, const T& c) {
  using std::exp;
  using std::log;
  using std::log1p;
  using U = ScalarPartType<T>;
  const T d = (z - c) / a;
  if (ScalarPart(d) == U(0)) return T(0);  // the peak; log|d| would be -inf
  const T abs_d = ScalarPart(d) < U(0) ? -d : d;
  const T t = T(2) * b * log(abs_d);
  // Softplus in the form that cannot overflow: log(1 + e^t) = t + log(1 + e^-t) for t > 0.
  const T log_mu = ScalarPart(t) <= U(0) ? -log1p(exp(t)) : -(t + log1p(exp(-t)));
  if (!(ScalarPart(log_mu) >= -InferenceLimits<U>::kLogFloor)) {
    return T(-InferenceLimits<U>::kLogFloor);
  }
  return log_mu;
}

// log mu of an MF of the given kind with parameters params[0..kMembershipParamStride). Writes the
// value and returns true, or returns false (and writes nothing) for an unknown kind.
template <typename T>
inline bool LogMembership(MembershipKind kind, const T* params, const T& z, T* log_mu) {
  switch (kind) {
    case MembershipKind::kGaussian:
      *log_mu = GaussianLogMembership(z, params[kMfCentre], params[kMfWidth]);
      return true;
    case MembershipKind::kGeneralizedBell:
      *log_mu = BellLogMembership(z, params[kMfWidth], params[kMfShape], params[kMfCentre]);
      return true;
  }
  return false;
}

}  // namespace anfis::runtime
