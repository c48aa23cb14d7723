#pragma once
// An in-memory copy of an engine's state (particles, contact and bond history, walls,
// EngineState: clock, counters, broken-bond totals, thermal clock; partition), so several
// lab tests can start from the same specimen. Uses the same restore path as checkpoints.
#include <vector>

#include "parallel/engine.hpp"

namespace rockdem {

struct SpecimenState {
  ParticleStore particles;  // owned particles only
  ContactHistory history;
  std::vector<Wall> walls;
  EngineState engine;
  std::vector<int> owners;

  static SpecimenState save(const Engine& e);
  // Collective; the engine's settings (contact law etc.) are left as they are.
  void load(Engine& e) const;
};

}  // namespace rockdem
