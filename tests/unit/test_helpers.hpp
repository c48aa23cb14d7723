#pragma once
// Small helpers shared by the unit tests (header only; not globbed as a test source).
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>

#include "core/particles.hpp"

namespace rockdem::test {

// Local index of the owned particle with global id g. The engine sorts particles by
// cell on every rebuild, so indices must be looked up again after each step.
inline std::size_t index_of(const ParticleStore& p, GlobalId g) {
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.gid[i] == g) return i;
  throw std::runtime_error("gid not found");
}

inline double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Translational + rotational kinetic energy of the owned particles.
inline double kinetic_energy(const ParticleStore& p) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    e += 0.5 * p.m[i] * p.v[i].squaredNorm() + 0.5 * p.inertia[i] * p.w[i].squaredNorm();
  return e;
}

inline Vec3 linear_momentum(const ParticleStore& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.n_owned; ++i) s += p.m[i] * p.v[i];
  return s;
}

// Angular momentum about the origin: sum m x x v + I w.
inline Vec3 angular_momentum(const ParticleStore& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.n_owned; ++i) s += p.m[i] * p.x[i].cross(p.v[i]) + p.inertia[i] * p.w[i];
  return s;
}

}  // namespace rockdem::test
