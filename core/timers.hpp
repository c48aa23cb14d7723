#pragma once
// Per-rank wall-clock accounting by phase; parallel/ reduces min/avg/max over ranks.
#include <array>
#include <chrono>
#include <string_view>

namespace rockdem {

enum class Phase : int { kNeigh, kContact, kBond, kHeat, kIntegrate, kComm, kOutput, kOther, kCount };

inline constexpr std::array<std::string_view, static_cast<int>(Phase::kCount)> kPhaseNames{
    "Neigh", "Contact", "Bond", "Heat", "Integrate", "Comm", "Output", "Other"};

class PhaseTimers {
 public:
  using Clock = std::chrono::steady_clock;
  void start(Phase ph) {
    current_ = ph;
    t0_ = Clock::now();
  }
  // Charge the time since start() to the running phase and start `next`.
  void next(Phase ph) {
    const auto now = Clock::now();
    seconds_[static_cast<int>(current_)] += std::chrono::duration<double>(now - t0_).count();
    current_ = ph;
    t0_ = now;
  }
  void stop() { next(Phase::kOther); }
  double seconds(Phase ph) const { return seconds_[static_cast<int>(ph)]; }
  const std::array<double, static_cast<int>(Phase::kCount)>& all() const { return seconds_; }
  void reset() { seconds_.fill(0.0); }

 private:
  std::array<double, static_cast<int>(Phase::kCount)> seconds_{};
  Phase current_ = Phase::kOther;
  Clock::time_point t0_ = Clock::now();
};

}  // namespace rockdem
