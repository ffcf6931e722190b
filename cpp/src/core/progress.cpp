#include "core/progress.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace tetcast {

void Progress::Start(uint64_t total, std::string unit) {
  {
    std::lock_guard<std::mutex> lock(unit_mutex_);
    unit_ = std::move(unit);
  }
  done_.store(0, std::memory_order_relaxed);
  total_.store(total, std::memory_order_relaxed);
}

std::string Progress::Unit() const {
  std::lock_guard<std::mutex> lock(unit_mutex_);
  return unit_;
}

namespace {

std::string WithCommas(uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string Seconds(double s) {
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  return buf;
}

}  // namespace

std::string DescribeProgress(uint64_t done, uint64_t total, const std::string& unit, double elapsed_s) {
  if (total == 0) return Seconds(elapsed_s);
  if (done > total) done = total;
  const double share = double(done) / double(total);
  std::string out = std::to_string(int(share * 100)) + "% of " + WithCommas(total) + " " + unit + ", " +
                    Seconds(elapsed_s);
  // Below 1% the rate says little about what is left.
  if (share >= 0.01 && done < total) out += ", about " + Seconds(elapsed_s * (1 - share) / share) + " left";
  return out;
}

ProgressDisplay::ProgressDisplay(std::string what, const Progress& progress, bool enabled, double quiet_for_s)
    : what_(std::move(what)), progress_(progress), quiet_for_s_(quiet_for_s) {
  if (enabled && isatty(STDERR_FILENO)) thread_ = std::thread([this] { Loop(); });
}

ProgressDisplay::~ProgressDisplay() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void ProgressDisplay::Loop() {
  const auto start = std::chrono::steady_clock::now();
  bool shown = false;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stop_; })) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed < quiet_for_s_) continue;
    const std::string line = DescribeProgress(progress_.Done(), progress_.Total(), progress_.Unit(), elapsed);
    std::fprintf(stderr, "\r%s: %s\033[K", what_.c_str(), line.c_str());
    std::fflush(stderr);
    shown = true;
  }
  if (shown) std::fprintf(stderr, "\r\033[K");  // the step's own summary line follows
}

}  // namespace tetcast
