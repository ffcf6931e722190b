// The real counter source: PAPI's low-level API (the high-level API switches itself off after its
// first error). Built without PAPI, a source that opens unusable, saying so.
#pragma once

#include <memory>

#include "measure/counter_source.h"

namespace tetcast {

std::unique_ptr<CounterSource> MakePapiCounterSource();

}  // namespace tetcast
