#pragma once
// Rank-0 progress line for long runs: step, simulated time, steps/s and ETA, printed at
// most every `every_seconds` of wall time. No collective calls (rank 0's clock decides).
#include <chrono>
#include <string>

namespace rockdem {

class Progress {
 public:
  Progress(std::string label, long total_steps, double every_seconds);
  void update(long done, double sim_time, const std::string& extra = {});
  double elapsed() const;
  // The expected total (an upper bound is fine: the ETA is then an upper bound too).
  void set_total(long total) { total_ = total; }
  void set_interval(double seconds) { every_ = seconds; }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  long total_;
  double every_;
  Clock::time_point start_, last_;
};

}  // namespace rockdem
