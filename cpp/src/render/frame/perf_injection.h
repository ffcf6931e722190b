// A deliberate slowdown for testing the performance gate, compiled only into the gate's self-test
// binary, tetcast-perfinject (cpp/CMakeLists.txt), whose bunyk and reference sources are built
// with TETCAST_PERF_INJECTION. There, setting TETCAST_INJECT_SLOWDOWN=N makes every segment those
// two composite do N extra operations: a change in a renderer's inner loop that the gate must
// catch. Everywhere else TETCAST_INJECTED_WORK() is empty. The hook sits in the two renderers'
// own loops, not in a shared header, so that no inline function has two definitions in one binary.
#pragma once

#ifdef TETCAST_PERF_INJECTION
#include <cstdlib>

namespace tetcast {

inline void InjectedWork() {
  static const long n = [] {
    const char* s = std::getenv("TETCAST_INJECT_SLOWDOWN");
    return s ? std::atol(s) : 0L;
  }();
  volatile double sink = 0;
  for (long i = 0; i < n; ++i) sink = sink + 1.0;
}

}  // namespace tetcast
#define TETCAST_INJECTED_WORK() ::tetcast::InjectedWork()
#else
#define TETCAST_INJECTED_WORK() ((void)0)
#endif
