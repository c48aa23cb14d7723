#include "core/contact_forces.hpp"

#include <cmath>

namespace rockdem {

ContactTally compute_pair_forces(ParticleStore& p, PairList& pl, const LinearContactParams& law,
                                 double dt) {
  ContactTally tally;
  const std::size_t n_owned = p.n_owned;
  for (std::size_t i = 0; i < n_owned; ++i) {
    const Vec3 xi = p.x[i];
    const double ri = p.r[i];
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) {
      const std::uint32_t j = pl.j[k];
      const Vec3 d = p.x[j] - xi;
      const double dist2 = d.squaredNorm();
      const double rsum = ri + p.r[j];
      ContactState& s = pl.state[k];
      if (dist2 >= rsum * rsum) {
        if (s.active()) s = ContactState{};  // inactive unbonded contact: history deleted (§3.4)
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec3 n = d / dist;
      const double overlap = rsum - dist;
      // Contact point at the middle of the overlap region.
      const Vec3 xc = xi + (ri - 0.5 * overlap) * n;
      const Vec3 arm_i = xc - xi;
      const Vec3 arm_j = xc - p.x[j];
      const Vec3 vrel = (p.v[j] + p.w[j].cross(arm_j)) - (p.v[i] + p.w[i].cross(arm_i));
      const double m_eff = law.has_dashpots() ? p.m[i] * p.m[j] / (p.m[i] + p.m[j]) : 0.0;
      const double twist = 0.5 * (p.w[i] + p.w[j]).dot(n) * dt;
      const Vec3 fc = linear_contact_force(law, pl.kn[k], pl.ks[k], overlap, n, vrel, dt, m_eff, twist, s);
      p.f[j] += fc;
      p.f[i] -= fc;
      p.t[j] += arm_j.cross(fc);
      p.t[i] -= arm_i.cross(fc);
      ++tally.touching;
    }
  }
  return tally;
}

double contact_force_sum(const PairList& pl) {
  double sum = 0.0;
  for (const ContactState& s : pl.state)
    if (s.fn > 0.0) sum += std::sqrt(s.fn * s.fn + s.fs.squaredNorm());
  return sum;
}

void compute_wall_forces(ParticleStore& p, WallPairList& wl, std::span<const Wall> walls,
                         const LinearContactParams& law, double dt, std::vector<WallLoad>& loads) {
  loads.assign(walls.size(), WallLoad{});
  LinearContactParams wall_law = law;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = wl.offset[i]; k < wl.offset[i + 1]; ++k) {
      const std::uint16_t w = wl.wall[k];
      ContactState& s = wl.state[k];
      const WallContactGeometry g = wall_geometry(walls[w].shape, p.x[i], p.r[i]);
      if (g.overlap <= 0.0) {
        s = ContactState{};
        continue;
      }
      const Vec3 arm = g.point - p.x[i];
      const Vec3 vrel = g.wall_velocity - (p.v[i] + p.w[i].cross(arm));
      wall_law.fric = walls[w].fric;
      // Walls do not spin in this model (no wall angular velocity yet): half the ball's spin.
      const double twist = 0.5 * p.w[i].dot(g.normal) * dt;
      const Vec3 fc = linear_contact_force(wall_law, wl.kn[k], wl.ks[k], g.overlap, g.normal, vrel,
                                           dt, p.m[i], twist, s);
      // fc acts on the wall (body 2); the ball feels -fc.
      p.f[i] -= fc;
      p.t[i] -= arm.cross(fc);
      WallLoad& L = loads[w];
      L.force += fc;
      L.normal += s.fn;
      L.stiffness += wl.kn[k];
      ++L.contacts;
    }
  }
}

}  // namespace rockdem
