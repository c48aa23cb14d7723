#include "scenarios/blocks/specimen_state.hpp"

namespace rockdem {

SpecimenState SpecimenState::save(const Engine& e) {
  SpecimenState s;
  s.history = e.current_history();
  s.particles = e.particles();
  s.particles.resize(s.particles.n_owned);
  s.walls = e.walls();
  s.time = e.time();
  s.dt = e.dt();
  s.step = e.step_index();
  s.counters = e.counters();
  s.owners = e.decomposition().owner_map();
  return s;
}

void SpecimenState::load(Engine& e) const {
  e.particles() = particles;
  e.walls() = walls;
  e.restore(history, time, step, dt, counters, &owners);
}

}  // namespace rockdem
