// Hardware counters for a frame. Availability is probed at run time: on a machine without counters
// (this one: a VM whose perf_event component is disabled) every event is recorded as missing with
// the source's own reason, and the run goes on. Built without PAPI, the reason says so.
//
// The values come from a CounterSource (measure/counter_source.h): PAPI by default, a fake in the
// tests, so that the path that reads values and records failures is tested on any machine.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "measure/counter_source.h"

namespace tetcast {

class PapiCounters {
 public:
  // The events the thesis's cache study corroborates with: L1 and L2 data-cache misses, cycles,
  // instructions, branch mispredictions.
  static const std::vector<std::string>& EventNames();

  PapiCounters();  // PAPI (measure/papi_counter_source.h)
  explicit PapiCounters(std::unique_ptr<CounterSource> source);
  ~PapiCounters();
  PapiCounters(const PapiCounters&) = delete;
  PapiCounters& operator=(const PapiCounters&) = delete;

  // Starts counting the events that could be added; a no-op if none could.
  void Start();
  // Stops and keeps the values.
  void Stop();
  // {"available": bool, "reason": "...", "events": {name: {"value": N} | {"missing": reason}}}
  nlohmann::json ToJson() const;

 private:
  struct Event {
    std::string name;
    bool added = false;
    std::string missing_reason;
    long long value = 0;
  };
  // A failed start or stop: no value is trustworthy, every event is missing for that reason.
  void LoseAll(const std::string& reason);

  std::unique_ptr<CounterSource> source_;
  std::vector<Event> events_;
  bool running_ = false;
  bool available_ = false;
  std::string reason_;
};

}  // namespace tetcast
