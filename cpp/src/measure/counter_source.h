// Where hardware counter values come from, behind PapiCounters (measure/papi_counters.h): the
// real source is PAPI's low-level API (measure/papi_counter_source.h); the tests put a fake one in
// its place, since the reading path never runs on a machine without counters.
//
// Every call reports failure as a reason (a non-empty string naming the call and its error, as
// "PAPI_start: Permission level does not permit operation"), never by throwing: a missing counter
// is recorded, not a crash.
#pragma once

#include <string>
#include <vector>

namespace tetcast {

class CounterSource {
 public:
  struct Opening {
    bool usable = false;  // false: no event can be added at all
    // Why not usable; when usable, what may still make events fail (e.g. a disabled component).
    std::string reason;
  };

  virtual ~CounterSource() = default;

  // Probes the counters at run time; called once, before any other call.
  virtual Opening Open() = 0;
  // Adds an event by name to the set to count; "" if added, else the reason.
  virtual std::string Add(const std::string& event) = 0;
  // Starts counting the added events; "" or the reason.
  virtual std::string Start() = 0;
  // Stops counting; on success `values` holds one count per added event, in the order added.
  virtual std::string Stop(std::vector<long long>& values) = 0;
};

}  // namespace tetcast
