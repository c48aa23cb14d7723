#pragma once
// Law of motion (physics.md §3.2-3.3, §11.1): PFC's centred finite difference, i.e.
// velocity Verlet with velocities half a step behind positions, plus PFC local
// (non-viscous) damping  F_d = -alpha |F| sign(v)  per degree of freedom.
#include "core/particles.hpp"

namespace rockdem {

struct MotionParams {
  Vec3 gravity = Vec3::Zero();
  double local_damping = 0.0;  // alpha_d (0.7 for quasi-static PFC rock tests)
};

// v(t+dt/2) = v(t-dt/2) + (F + m g + F_d)/m dt ; likewise for omega with the torque.
// Owned particles only.
void update_velocities(ParticleStore& p, const MotionParams& mp, double dt);

// Sum over owned, free particles of |F + m g| with the forces of the last step (for the
// unbalanced-force ratio; computed on demand, not every step).
double unbalanced_force_sum(const ParticleStore& p, const Vec3& gravity);

// x(t+dt) = x(t) + v(t+dt/2) dt for owned particles. Returns the largest squared
// displacement since the last neighbour build.
double update_positions(ParticleStore& p, double dt);

// Zero force and torque of every (owned and ghost) particle.
void clear_forces(ParticleStore& p);

}  // namespace rockdem
