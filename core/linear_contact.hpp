#pragma once
// PFC linear contact model (physics.md §4): no-tension normal spring in absolute
// mode, incremental shear spring with Coulomb slip, optional viscous dashpots.
//
//   kn = pi min(R1,R2)^2 E* / L  (deformability method, L = R1+R2, or L = R for a wall)
//   ks = kn / kratio
//   Fn = kn * overlap                         (compression positive, >= 0)
//   Fs <- Fs - ks * dds ; |Fs| <= mu * Fn     (dds = tangential relative displacement)
//   dashpots: Fd = -2 beta sqrt(m_c k) * relative velocity (normal / tangential)
//
// Reads: overlap, contact normal n (body 1 -> 2), relative velocity of body 2 with
// respect to body 1 at the contact point, the stored shear force. Writes: the stored
// history and returns the total force acting on body 2 [N].
#include <cmath>
#include <numbers>

#include "core/contact_state.hpp"

namespace rockdem {

struct LinearContactParams {
  bool use_emod = true;  // deformability method (emod, kratio) or fixed (kn, ks)
  double emod = 1.0e8;   // effective modulus E* [Pa]
  double kratio = 1.0;   // kn/ks
  double kn = 1.0e6;     // fixed normal stiffness [N/m] (use_emod = false)
  double ks = 1.0e6;     // fixed shear stiffness [N/m]
  double fric = 0.5;     // Coulomb friction coefficient
  double beta_n = 0.0;   // normal critical-damping ratio
  double beta_s = 0.0;   // shear critical-damping ratio

  // Normal stiffness for two balls (r2 > 0) or a ball and a wall (r2 == 0).
  double normal_stiffness(double r1, double r2) const {
    if (!use_emod) return kn;
    const double rmin = (r2 > 0.0) ? std::min(r1, r2) : r1;
    const double length = r1 + r2;
    return std::numbers::pi * rmin * rmin * emod / length;
  }
  double shear_stiffness(double knormal) const { return use_emod ? knormal / kratio : ks; }
  bool has_dashpots() const { return beta_n > 0.0 || beta_s > 0.0; }
};

// Rotate a stored tangential vector into the plane normal to n (LAMMPS/LIGGGHTS-style frame
// update; physics.md §3.5) without restoring its length: the normal turns by ~1e-6 rad per
// step, so the projection shortens the vector by ~1e-12 per step (1e-6 over a million
// steps), far below the Coulomb, stiffness and strength uncertainties, and saves a division
// and a square root per contact and per bond vector per step (the hottest loops). Used for
// the frictional shear force and the bond's shear force and bending moment.
inline void project_to_plane_fast(Vec3& v, const Vec3& n) { v -= v.dot(n) * n; }

// Turn a tangential vector about n by `angle` (the pair's mean spin about the normal times
// dt), so the stored force is carried round when both bodies spin together (§3.5 step 2).
inline void rotate_about_normal(Vec3& v, const Vec3& n, double angle) {
  // Second-order series of the exact rotation (angles are ~1e-6 rad per step); this avoids
  // a sin/cos per contact per step.
  if (angle == 0.0) return;
  v += angle * n.cross(v) - (0.5 * angle * angle) * v;
}

// `twist` = 0.5 (w1 + w2) . n dt, the frame rotation about the normal over the step.
// Always inlined: it is the body of the hottest loop (GCC otherwise emits a call per contact).
[[gnu::always_inline]] inline Vec3 linear_contact_force(const LinearContactParams& p, double kn, double ks,
                                                        double overlap, const Vec3& n, const Vec3& vrel, double dt,
                                                        double m_eff, double twist, ContactState& s) {
  const double fn = kn * overlap;  // absolute mode, overlap > 0 here
  const double vn = vrel.dot(n);
  const Vec3 vt = vrel - vn * n;
  project_to_plane_fast(s.fs, n);
  rotate_about_normal(s.fs, n, twist);
  s.fs -= ks * dt * vt;
  const double fs_max = p.fric * fn;
  const double fs2 = s.fs.squaredNorm();
  bool slipping = false;
  if (fs2 > fs_max * fs_max) {
    s.fs *= fs_max / std::sqrt(fs2);
    slipping = true;
  }
  s.fn = fn;
  Vec3 force = fn * n + s.fs;
  if (p.beta_n > 0.0) {
    // dp_mode 1: the normal dashpot cannot pull the bodies together (no tension).
    const double fd = -2.0 * p.beta_n * std::sqrt(m_eff * kn) * vn;
    force += std::max(fd, -fn) * n;
  }
  if (p.beta_s > 0.0 && !slipping) force -= 2.0 * p.beta_s * std::sqrt(m_eff * ks) * vt;
  return force;
}

}  // namespace rockdem
