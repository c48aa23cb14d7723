#include "parallel/timing_report.hpp"

#include <fmt/format.h>

namespace rockdem {

namespace {
struct MinAvgMax {
  double min, avg, max;
};
MinAvgMax spread(const Comm& c, double v) { return {c.min(v), c.sum(v) / c.size, c.max(v)}; }

// Rank 0's share names on every rank (ranks register the same hooks, but the table must not
// trust that: each rank reports its own seconds for rank 0's names, 0 for a name it lacks).
std::vector<std::string> hook_names(const Comm& c, const std::map<std::string, double>& seconds) {
  std::string joined;
  if (c.root())
    for (const auto& [name, s] : seconds) joined += name + '\n';
  long n = static_cast<long>(joined.size());
  MPI_Bcast(&n, 1, MPI_LONG, 0, c.comm);
  joined.resize(static_cast<std::size_t>(n));
  MPI_Bcast(joined.data(), static_cast<int>(n), MPI_CHAR, 0, c.comm);
  std::vector<std::string> names;
  for (std::size_t a = 0, b; (b = joined.find('\n', a)) != std::string::npos; a = b + 1)
    names.push_back(joined.substr(a, b - a));
  return names;
}

std::string row(const std::string& name, const MinAvgMax& s, double total) {
  const double var = s.avg > 0 ? 100.0 * (s.max - s.min) / s.avg : 0.0;
  return fmt::format("{:<16}|{:>11.4g} |{:>11.4g} |{:>11.4g} |{:>7.1f} |{:>7.2f}\n", name, s.min, s.avg, s.max, var,
                     total > 0 ? 100.0 * s.avg / total : 0.0);
}
}  // namespace

std::string timing_report(const Engine& e, long steps) {
  const Comm& c = e.comm();
  const auto seconds = e.timers().until_now();
  double mine = 0.0;
  for (double s : seconds) mine += s;
  const MinAvgMax sum = spread(c, mine);
  const double total = sum.max;  // the loop's wall time: the slowest rank's
  std::string out;
  out += fmt::format("Loop time {:.4g} s on {} ranks for {} steps with {} particles\n", total, c.size, steps,
                     c.sum(static_cast<long>(e.particles().n_owned)));
  out += fmt::format("{:<16}|{:>11} |{:>11} |{:>11} |{:>7} |{:>7}\n", "Section", "min time", "avg time", "max time",
                     "%varavg", "%total");
  const std::string rule = "----------------+------------+------------+------------+--------+--------\n";
  out += rule;
  for (int k = 0; k < kPhaseCount; ++k) {
    out += row(std::string(kPhaseNames[k]), spread(c, seconds[k]), sum.avg);
    if (static_cast<Phase>(k) != Phase::kControl) continue;
    const auto& by_name = e.timers().shares();
    for (const std::string& name : hook_names(c, by_name)) {
      const auto it = by_name.find(name);
      out += row("  " + name, spread(c, it == by_name.end() ? 0.0 : it->second), sum.avg);
    }
  }
  out += rule;
  out += row("Total", sum, sum.avg);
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
