// The exact integer rounding every prediction uses (spec A.7.2, A.8.3): encoder and decoder
// compute the same predictions bit for bit.
#pragma once

#include <cstdint>

namespace morphpack {

// floor(a / b) for b > 0, on any sign of a.
inline int64_t FloorDiv(int64_t a, int64_t b) {
  int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// floor(a / b) for b > 0 through one double division, which is exact for |a| < 2^52: a and b
// convert exactly; if b divides a the quotient is exact, otherwise a / b lies at least 1/b
// from every integer while the division's rounding error is at most |a / b| 2^-53 < 1/b.
// The decoder divides once per coefficient; an integer division costs several times more.
inline int64_t FloorDivFast(int64_t a, int64_t b) {
  constexpr int64_t kExact = int64_t(1) << 52;
  if (a < kExact && a > -kExact) {
    const double x = double(a) / double(b);
    const int64_t t = int64_t(x);  // truncation toward zero, then down for negatives
    return double(t) > x ? t - 1 : t;
  }
  return FloorDiv(a, b);
}

// Neighbourhood average, rounded half up: floor((2*sum + n) / (2n)) (spec A.8.3).
inline int32_t NeighbourhoodAverage(int64_t sum, int64_t n) {
  return int32_t(FloorDivFast(2 * sum + n, 2 * n));
}

}  // namespace morphpack
