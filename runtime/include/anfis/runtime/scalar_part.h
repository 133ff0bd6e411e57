// ScalarPart(v): the plain floating-point value of a scalar that may be an automatic-
// differentiation jet, and a finiteness test that works for every scalar runtime/ is
// instantiated with (float, double, ceres::Jet<double, N>).
//
// runtime/ must not include third-party headers, so jets are recognised structurally: any type
// with a public value member `a` (ceres::Jet keeps its value in `a` and its derivatives in `v`).
// Branches in runtime/ (clamps, maxima, finiteness) look only at the value part, so they behave
// identically for a double and for a jet carrying that double.
#pragma once

#include <utility>

#include "anfis/runtime/scalar_math.h"

namespace anfis::runtime {

inline double ScalarPart(double v) { return v; }
inline float ScalarPart(float v) { return v; }

// A jet: its value part (recursively, for a jet of a jet of double with the overloads above).
template <typename J>
inline auto ScalarPart(const J& v) -> decltype(ScalarPart(v.a)) {
  return ScalarPart(v.a);
}

// The floating-point type underneath T: double for double and ceres::Jet<double, N>.
template <typename T>
using ScalarPartType = decltype(ScalarPart(std::declval<const T&>()));

// True when the value part of v is neither NaN nor infinite (derivative parts are not looked at).
template <typename T>
inline bool IsFiniteScalar(const T& v) {
  return IsFinite(ScalarPart(v));
}

}  // namespace anfis::runtime
