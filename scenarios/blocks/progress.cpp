#include "scenarios/blocks/progress.hpp"

#include <fmt/format.h>

#include "io/log.hpp"

namespace rockdem {

Progress::Progress(std::string label, long total_steps, double every_seconds)
    : label_(std::move(label)), total_(total_steps), every_(every_seconds), start_(Clock::now()), last_(start_) {}

double Progress::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::update(long done, double sim_time, const std::string& extra) {
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_).count() < every_) return;
  last_ = now;
  const double el = elapsed();
  const double rate = el > 0 ? done / el : 0.0;
  std::string eta = "?";
  if (total_ > 0 && rate > 0) {
    const double s = (total_ - done) / rate;
    eta = s > 3600 ? fmt::format("{:.1f} h", s / 3600)
          : s > 60 ? fmt::format("{:.1f} min", s / 60)
                   : fmt::format("{:.0f} s", s);
  }
  log::info("[{}] step {:>9} / {}  t = {:.4e} s  {:.0f} steps/s  ETA {}  {}", label_, done, total_, sim_time, rate, eta,
            extra);
}

}  // namespace rockdem
