#pragma once
// Per-rank wall-clock accounting by phase; parallel/ reduces min/avg/max over ranks.
//
// Exactly one phase runs at any time, from construction (or reset()) on, so the phases add
// up to the wall time since then. Bonds have no phase of their own: they are computed in
// the contact loop, and timing them apart would take a clock read per bonded pair.
#include <array>
#include <chrono>
#include <map>
#include <string>
#include <string_view>

namespace rockdem {

enum class Phase : int { kNeigh, kContact, kWalls, kHeat, kIntegrate, kComm, kControl, kOutput, kOther, kCount };

inline constexpr int kPhaseCount = static_cast<int>(Phase::kCount);

// kWalls: the ball-wall contacts (planes, cylinders and meshes such as the cutters), so that a
// mesh's cost shows apart from the ball-ball contacts and bonds (kContact).
// kControl: the step hooks (scenario controllers such as wall servos); kOutput: snapshots,
// checkpoints and CSV rows written by scenarios; kOther: everything else (setup, scenario
// logic between steps, statistics).
inline constexpr std::array<std::string_view, kPhaseCount> kPhaseNames{"Neigh",   "Contact+Bond", "Walls",
                                                                       "Heat",    "Integrate",    "Comm",
                                                                       "Control", "Output",       "Other"};

class PhaseTimers {
 public:
  using Clock = std::chrono::steady_clock;
  // Charge the time since the last switch to the running phase and start `next`.
  void next(Phase ph) {
    const auto now = Clock::now();
    seconds_[static_cast<int>(current_)] += std::chrono::duration<double>(now - t0_).count();
    current_ = ph;
    t0_ = now;
  }
  void stop() { next(Phase::kOther); }
  Phase current() const { return current_; }
  double seconds(Phase ph) const { return seconds_[static_cast<int>(ph)]; }
  // Seconds per phase including the running phase's time so far: they add up to elapsed().
  std::array<double, kPhaseCount> until_now() const {
    std::array<double, kPhaseCount> s = seconds_;
    s[static_cast<int>(current_)] += std::chrono::duration<double>(Clock::now() - t0_).count();
    return s;
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  // Named shares of a phase (each step hook's part of Control) [s]: the caller adds to the
  // returned counter, which stays valid for the timers' life.
  double* share(const std::string& name) { return &shares_[name]; }
  const std::map<std::string, double>& shares() const { return shares_; }
  // Zero every phase and share and count from now; the running phase goes on.
  void reset() {
    seconds_.fill(0.0);
    for (auto& [name, s] : shares_) s = 0.0;
    start_ = t0_ = Clock::now();
  }

 private:
  std::array<double, kPhaseCount> seconds_{};
  std::map<std::string, double> shares_;  // std::map: the counters never move
  Phase current_ = Phase::kOther;
  Clock::time_point start_ = Clock::now();
  Clock::time_point t0_ = start_;
};

// Charges its scope to one phase, then resumes the phase that was running.
class ScopedPhase {
 public:
  ScopedPhase(PhaseTimers& t, Phase ph) : t_(t), resume_(t.current()) { t_.next(ph); }
  ~ScopedPhase() { t_.next(resume_); }
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  PhaseTimers& t_;
  Phase resume_;
};

}  // namespace rockdem
