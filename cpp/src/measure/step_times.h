// The wall time and resident memory of the named steps of one phase (a renderer's preparation:
// topology, curve order, compaction), so that a run on a mesh of tens of millions of tets says
// where its preparation time and memory went, not only their sum.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "measure/process_memory.h"
#include "measure/stopwatch.h"

namespace tetcast {

class StepTimes {
 public:
  struct Step {
    std::string name;
    double seconds = 0;
    std::size_t rss_bytes = 0;  // resident set when the step ended (0 where unavailable)
  };

  // Ends the running step, if any, and starts `name`.
  void Begin(std::string name) {
    End();
    running_ = std::move(name);
    clock_ = Stopwatch();
  }
  // Ends the running step, if any.
  void End() {
    if (running_.empty()) return;
    steps_.push_back({std::move(running_), clock_.Seconds(), CurrentRssBytes()});
    running_.clear();
  }
  void Clear() {
    steps_.clear();
    running_.clear();
  }
  const std::vector<Step>& Steps() const { return steps_; }

 private:
  std::vector<Step> steps_;
  std::string running_;
  Stopwatch clock_;
};

}  // namespace tetcast
