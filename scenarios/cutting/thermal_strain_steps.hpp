#pragma once
// Thermal strains applied quasi-statically before a cut (readings (b) and (c) of the hot
// cutter, docs/cutting.md): the pending change T - temp_ref of every ball is turned into ball
// growth and bond force in equal increments, each followed by a relaxation, as the furnace does
// (scenarios/blocks/furnace.hpp). Walls and hooks are the caller's: a confining servo
// registered on the engine keeps working during the relaxations.
#include "parallel/engine.hpp"

namespace rockdem {

struct StrainSteps {
  long increments = 20;       // equal strain increments, each followed by a relaxation
  long relax_steps = 1000;    // most mechanical steps after each increment
  long relax_min = 50;        // fewest
  double relax_ratio = 1e-3;  // unbalanced-force ratio that ends a relaxation early
};

// 1/n of the pending change, then 1/(n-1) of the rest, ... 1/1, each increment followed by up
// to relax_steps mechanical steps (ending early, after relax_min and on a multiple of 25, once
// the unbalanced-force ratio is below relax_ratio). Nothing per ball needs keeping across the
// relaxations' migrations: the pending change is the state. Returns the mechanical steps.
// Collective.
long apply_strains_in_steps(Engine& e, const StrainSteps& s);

// In-step conduction off for the life of the object: with thermal.couple_expansion every
// conduction pass would apply the whole pending strain at once, and over the relaxations'
// microseconds it would move no heat anyway.
class ThermalCouplingPause {
 public:
  explicit ThermalCouplingPause(Engine& e);
  ~ThermalCouplingPause();
  ThermalCouplingPause(const ThermalCouplingPause&) = delete;
  ThermalCouplingPause& operator=(const ThermalCouplingPause&) = delete;

 private:
  Engine& e_;
  long every_;
};

}  // namespace rockdem
