// The few math functions runtime/ needs, for float and double, without the heap or exceptions.
//
// <cmath> is part of every hosted and newlib toolchain this project targets; IsFinite is written
// out so that -ffast-math builds (which may fold std::isfinite to true) still reject NaN/Inf.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace anfis::runtime {

inline bool IsFinite(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & 0x7ff0000000000000ULL) != 0x7ff0000000000000ULL;
}

inline bool IsFinite(float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & 0x7f800000U) != 0x7f800000U;
}

}  // namespace anfis::runtime
