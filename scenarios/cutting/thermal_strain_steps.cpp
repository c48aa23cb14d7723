#include "scenarios/cutting/thermal_strain_steps.hpp"

#include <algorithm>

namespace rockdem {

namespace {
long relax(Engine& e, const StrainSteps& s) {
  long k = 0;
  while (k < s.relax_steps) {
    e.step();
    ++k;
    if (k >= s.relax_min && k % 25 == 0 && e.stats().unbalanced_ratio() < s.relax_ratio) break;
  }
  return k;
}
}  // namespace

long apply_strains_in_steps(Engine& e, const StrainSteps& s) {
  const long n = std::max(1L, s.increments);
  long steps = 0;
  for (long k = 0; k < n; ++k) {
    e.apply_thermal_strains(1.0 / static_cast<double>(n - k));
    steps += relax(e, s);
  }
  return steps;
}

ThermalCouplingPause::ThermalCouplingPause(Engine& e) : e_(e), every_(e.settings().thermal.couple_every) {
  if (every_ != 0) e_.set_thermal_coupling(0);
}

ThermalCouplingPause::~ThermalCouplingPause() {
  if (every_ != 0) e_.set_thermal_coupling(every_);
}

}  // namespace rockdem
