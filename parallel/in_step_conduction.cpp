#include "parallel/in_step_conduction.hpp"

#include <algorithm>
#include <vector>

#include "parallel/engine.hpp"

namespace rockdem {

double InStepConduction::begin(Engine& e) {
  const long every = e.s_.thermal.couple_every;
  active_ = every > 0 && (e.st_.step + 1) % every == 0;
  if (!active_) return 0.0;
  dt_th_ = static_cast<double>(every) * e.st_.dt;
  std::fill(e.p_.heat.begin(), e.p_.heat.end(), 0.0);
  return 1.0 / e.s_.thermal.resistance;
}

void InStepConduction::fuse(Engine& e) {
  if (!active_) return;
  e.timers_.next(Phase::kHeat);
  // The ball-ball pipes were summed into p.heat by this step's contact loop.
  e.thermal_tally_.pipes = e.tally_.touching;
  std::vector<double> wall_heat;
  e.thermal_tally_.wall_pipes = accumulate_wall_pipe_heat(e.p_, e.wpairs_, e.walls_, e.s_.thermal, wall_heat);
  e.sum_wall_heat(wall_heat);
}

void InStepConduction::finish(Engine& e) {
  if (!active_) return;
  e.advance_temperatures(dt_th_);
  if (e.s_.thermal.couple_expansion) e.apply_thermal_strains(1.0);
}

}  // namespace rockdem
