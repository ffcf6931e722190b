// Progress of a long step, shown on a terminal.
//
// A Progress counts the units of work done out of a total, from any thread (a relaxed atomic add
// per unit of hundreds or thousands of rays, never per ray). A ProgressDisplay prints
//   tetcast render: 42% of 2,900 visible faces, 12 s, about 17 s left
// on stderr about once a second, rewriting one line, once the step has run for a few seconds and
// only when stderr is a terminal: workflow logs, quiet runs and short steps print nothing.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace tetcast {

class Progress {
 public:
  // A new total, in `unit`s ("visible faces", "rows", "tets"); the count starts again at 0.
  void Start(uint64_t total, std::string unit);
  void Add(uint64_t n = 1) { done_.fetch_add(n, std::memory_order_relaxed); }
  uint64_t Done() const { return done_.load(std::memory_order_relaxed); }
  uint64_t Total() const { return total_.load(std::memory_order_relaxed); }
  std::string Unit() const;

 private:
  std::atomic<uint64_t> done_{0}, total_{0};
  mutable std::mutex unit_mutex_;
  std::string unit_;
};

// "42% of 2,900 visible faces, 12 s, about 17 s left" (the estimate only once a share is done).
std::string DescribeProgress(uint64_t done, uint64_t total, const std::string& unit, double elapsed_s);

class ProgressDisplay {
 public:
  // Shows `progress` under the label `what` while this object lives. `enabled` false (or stderr
  // not a terminal) shows nothing; `quiet_for_s`: nothing before this many seconds.
  ProgressDisplay(std::string what, const Progress& progress, bool enabled, double quiet_for_s = 3.0);
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

 private:
  void Loop();

  std::string what_;
  const Progress& progress_;
  double quiet_for_s_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace tetcast
