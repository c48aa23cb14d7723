#pragma once
// Reading the tables every scenario shares ([particles], [contact], [motion], [engine])
// into the engine's settings, with the documented defaults and checks.
#include "io/config.hpp"
#include "parallel/engine.hpp"

namespace rockdem {

struct ParticleSpec {
  double radius_min = 0.5e-3;   // [m]
  double radius_max = 0.83e-3;  // [m]
  double density = 2650.0;      // [kg/m^3]
  double temperature = 298.15;  // initial temperature [K]
  // Radius of particle `gid`, uniform in [radius_min, radius_max], seeded by gid.
  double radius_of(std::uint64_t seed, std::int64_t gid) const;
  double mean_volume() const;  // E[4/3 pi r^3] of the uniform distribution
};

ParticleSpec read_particle_spec(Config& cfg);
EngineSettings read_engine_settings(Config& cfg);

}  // namespace rockdem
