#include "core/integrate.hpp"

#include <cmath>

namespace rockdem {

namespace {
inline double damped(double force, double vel, double alpha) {
  // sign(0) = 0: a particle at rest gets no damping force.
  const double s = (vel > 0.0) ? 1.0 : (vel < 0.0 ? -1.0 : 0.0);
  return force - alpha * std::abs(force) * s;
}
}  // namespace

void update_velocities(ParticleStore& p, const MotionParams& mp, double dt) {
  const double a = mp.local_damping;
  const std::size_t n = p.n_owned;
  if (a == 0.0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (p.flags[i] & kFixedVelocity) continue;
      p.v[i] += (p.f[i] + p.m[i] * mp.gravity) * (dt / p.m[i]);
      p.w[i] += p.t[i] * (dt / p.inertia[i]);
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (p.flags[i] & kFixedVelocity) continue;
    const Vec3 F = p.f[i] + p.m[i] * mp.gravity;
    const double inv_m = dt / p.m[i];
    const double inv_i = dt / p.inertia[i];
    for (int d = 0; d < 3; ++d) {
      p.v[i][d] += damped(F[d], p.v[i][d], a) * inv_m;
      p.w[i][d] += damped(p.t[i][d], p.w[i][d], a) * inv_i;
    }
  }
}

double unbalanced_force_sum(const ParticleStore& p, const Vec3& gravity) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (!(p.flags[i] & kFixedVelocity)) sum += (p.f[i] + p.m[i] * gravity).norm();
  return sum;
}

double update_positions(ParticleStore& p, double dt) {
  double max2 = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    p.x[i] += p.v[i] * dt;
    max2 = std::max(max2, (p.x[i] - p.x_build[i]).squaredNorm());
  }
  return max2;
}

void clear_forces(ParticleStore& p) {
  std::fill(p.f.begin(), p.f.end(), Vec3::Zero());
  std::fill(p.t.begin(), p.t.end(), Vec3::Zero());
}

}  // namespace rockdem
