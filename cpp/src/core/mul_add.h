// a * b + c, fused (one rounding) when the build targets FMA hardware (TETCAST_ARCH, e.g.
// x86-64-v3), else the two operations. The build turns the compiler's own contraction off
// (cmake/isa_level.cmake) so that results do not depend on how it happens to fuse; code that
// wants the speed of fused multiply-adds says so with this, and accepts that its float results
// differ in the last bits between an FMA build and a baseline one. Only evfray-fast does.
#pragma once

#include <cmath>

namespace tetcast {

template <typename Real>
[[gnu::always_inline]] inline Real MulAdd(Real a, Real b, Real c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

}  // namespace tetcast
