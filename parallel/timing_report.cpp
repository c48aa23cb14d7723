#include "parallel/timing_report.hpp"

#include <fmt/format.h>

namespace rockdem {

namespace {
struct MinAvgMax {
  double min, avg, max;
};
MinAvgMax spread(const Comm& c, double v) { return {c.min(v), c.sum(v) / c.size, c.max(v)}; }
}  // namespace

std::string timing_report(const Engine& e, double loop_seconds, long steps) {
  const Comm& c = e.comm();
  auto& timers = const_cast<Engine&>(e).timers();
  std::string out;
  const double total = c.max(loop_seconds);
  out += fmt::format("Loop time {:.4g} s on {} ranks for {} steps with {} particles\n", total, c.size, steps,
                     c.sum(static_cast<long>(e.particles().n_owned)));
  out += fmt::format("{:<10}|{:>11} |{:>11} |{:>11} |{:>7} |{:>7}\n", "Section", "min time", "avg time",
                     "max time", "%varavg", "%total");
  out += "----------+------------+------------+------------+--------+--------\n";
  for (int k = 0; k < static_cast<int>(Phase::kCount); ++k) {
    const auto s = spread(c, timers.all()[k]);
    const double var = s.avg > 0 ? 100.0 * (s.max - s.min) / s.avg : 0.0;
    out += fmt::format("{:<10}|{:>11.4g} |{:>11.4g} |{:>11.4g} |{:>7.1f} |{:>7.2f}\n", kPhaseNames[k], s.min,
                       s.avg, s.max, var, total > 0 ? 100.0 * s.avg / total : 0.0);
  }
  const auto nl = spread(c, static_cast<double>(e.particles().n_owned));
  const auto ng = spread(c, static_cast<double>(e.particles().n_ghost()));
  const auto nn = spread(c, static_cast<double>(e.pairs().size()));
  out += fmt::format("\nNlocal:   {:>12.0f} ave {:>12.0f} max {:>12.0f} min\n", nl.avg, nl.max, nl.min);
  out += fmt::format("Nghost:   {:>12.0f} ave {:>12.0f} max {:>12.0f} min\n", ng.avg, ng.max, ng.min);
  out += fmt::format("Neighs:   {:>12.0f} ave {:>12.0f} max {:>12.0f} min\n", nn.avg, nn.max, nn.min);
  const auto& cnt = e.counters();
  out += fmt::format("Neighbor list builds = {}, dangerous builds = {}, repartitions = {}, migrated = {}\n",
                     cnt.rebuilds, cnt.dangerous, cnt.repartitions, c.sum(cnt.migrated));
  const double n = static_cast<double>(c.sum(static_cast<long>(e.particles().n_owned)));
  if (total > 0 && steps > 0)
    out += fmt::format("Performance: {:.4g} particle-steps/s ({:.4g} per rank)\n", n * steps / total,
                       n * steps / total / c.size);
  return c.root() ? out : std::string{};
}

}  // namespace rockdem
