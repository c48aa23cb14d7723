// Two-sphere impacts against closed-form solutions of the linear contact model
// (physics.md §3.3, §4.1-4.3).
//
// Leapfrog facts used for the tolerances below (x_n positions, v_{n+1/2} half-step
// velocities, a linear spring of frequency w = sqrt(k/m_eff) while the overlap is > 0):
//  * Inside the contact the scheme conserves Q = 1/2 m v_{n+1/2}^2 + 1/2 k d_n d_{n+1}
//    exactly (d = overlap).  Outside it conserves the kinetic energy exactly.  At the
//    entry step (d_m <= 0 < d_{m+1}) and the exit step the two differ by
//    1/2 k |d_m| d_{m+1} <= 1/2 k (v dt / 2)^2, i.e. at most (w dt)^2 / 4 of the
//    relative kinetic energy each.  Hence |dKE| / KE_rel <= (w dt)^2 / 2 and the
//    relative speed after separation is within (w dt)^2 / 4 of the speed before.
//  * The sampled contact duration (number of steps with d > 0, times dt) differs from
//    the duration of the discrete trajectory by less than one dt; the discrete
//    half-period pi / w~ with sin(w~ dt/2) = w dt/2 differs from pi / w by a relative
//    (w dt)^2 / 24 (< 0.01 dt here).  Tolerance: 1.5 dt.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;
using rockdem::test::index_of;

namespace {

constexpr double kPi = std::numbers::pi;

EngineSettings base_settings() {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 1.0e6;
  s.contact.ks = 1.0e6;
  s.contact.fric = 0.0;
  s.contact.beta_n = 0.0;
  s.contact.beta_s = 0.0;
  s.motion.gravity = Vec3::Zero();
  s.motion.local_damping = 0.0;
  s.skin = 1.0e-4;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  return s;
}

struct ImpactRecord {
  long steps_in_contact = 0;
  double max_overlap = 0.0;
  bool separated = false;
};

// Step until the two particles (gids 0 and 1) have touched and separated again.
ImpactRecord run_impact(Engine& e, long max_steps) {
  ImpactRecord rec;
  bool touched = false;
  long after = 0;
  for (long k = 0; k < max_steps; ++k) {
    e.step();
    const auto& p = e.particles();
    const std::size_t a = index_of(p, 0), b = index_of(p, 1);
    const double overlap = p.r[a] + p.r[b] - (p.x[b] - p.x[a]).norm();
    if (overlap > 0.0) {
      touched = true;
      ++rec.steps_in_contact;
      rec.max_overlap = std::max(rec.max_overlap, overlap);
    } else if (touched && ++after >= 5) {
      rec.separated = true;
      break;
    }
  }
  return rec;
}

}  // namespace

TEST_CASE("head-on impact of equal spheres: duration pi sqrt(m_eff/kn), restitution 1", "[impact][contact]") {
  const double R = 1.0e-3, rho = 2650.0, kn = 1.0e6;
  const double m = test::sphere_mass(R, rho);
  const double meff = 0.5 * m;
  const double w = std::sqrt(kn / meff);
  const double tc = kPi / w;  // half period of the contact oscillation
  const double dt = tc / 50.0;
  const double wdt = w * dt;  // = pi/50

  EngineSettings s = base_settings();
  s.dt = dt;
  Engine e(Comm::world(), s);
  auto& p = e.particles();
  const double gap = 2.0e-6, v0 = 0.1;
  p.v[p.add_owned(0, Vec3(-(R + 0.5 * gap), 0, 0), R, rho)] = Vec3(v0, 0, 0);
  p.v[p.add_owned(1, Vec3(R + 0.5 * gap, 0, 0), R, rho)] = Vec3(-v0, 0, 0);
  const double ke0 = test::kinetic_energy(p);
  e.initialize();
  REQUIRE(e.pairs().size() == 1);
  CHECK(e.dt() == dt);

  const ImpactRecord rec = run_impact(e, 5000);
  REQUIRE(rec.separated);

  // Contact duration: tolerance 1.5 dt (see the header comment).
  const double duration = rec.steps_in_contact * dt;
  CHECK(std::abs(duration - tc) <= 1.5 * dt);

  // Kinetic energy after separation: |dKE|/KE <= (w dt)^2 / 2 (header comment; the centre
  // of mass is at rest so all the kinetic energy is relative).
  const double ke1 = test::kinetic_energy(e.particles());
  CHECK(std::abs(ke1 - ke0) <= 0.5 * wdt * wdt * ke0);

  // Velocities reversed: each speed within (w dt)^2/4 of v0, momentum zero to round-off.
  const auto& q = e.particles();
  const std::size_t a = index_of(q, 0), b = index_of(q, 1);
  CHECK(q.v[a].x() == Approx(-v0).epsilon(0.25 * wdt * wdt));
  CHECK(q.v[b].x() == Approx(v0).epsilon(0.25 * wdt * wdt));
  // Round-off: each step adds +-F dt/m to both velocities; ~100 steps of 1e-16 relative error.
  CHECK(test::linear_momentum(q).norm() <= 1e-12 * m * v0);
  // Head-on and frictionless: no spin can appear (torques are exactly zero for a central force).
  CHECK(q.w[a].norm() == 0.0);
  CHECK(q.w[b].norm() == 0.0);

  // Maximum overlap v_rel / w.  The sampled maximum is within A (1 - cos(w dt / 2)) of the
  // discrete amplitude A, and A differs from v_rel/w by O((w dt)^2 / 4) (invariant Q above):
  // tolerance (w dt)^2 relative.
  CHECK(rec.max_overlap == Approx(2.0 * v0 / w).epsilon(wdt * wdt));
}

TEST_CASE("deformability method: kn = pi min(R1,R2)^2 E* / (R1+R2), unequal spheres", "[impact][contact][emod]") {
  const double R1 = 1.0e-3, R2 = 0.5e-3, rho = 2650.0, emod = 1.0e8, kratio = 2.0;
  const double kn = kPi * R2 * R2 * emod / (R1 + R2);
  const double m1 = test::sphere_mass(R1, rho), m2 = test::sphere_mass(R2, rho);
  const double meff = m1 * m2 / (m1 + m2);
  const double w = std::sqrt(kn / meff);
  const double tc = kPi / w;
  const double dt = tc / 50.0;
  const double wdt = w * dt;

  EngineSettings s = base_settings();
  s.contact.use_emod = true;
  s.contact.emod = emod;
  s.contact.kratio = kratio;
  s.dt = dt;
  Engine e(Comm::world(), s);
  auto& p = e.particles();
  const double gap = 2.0e-6, v0 = 0.1;
  // Give the big sphere the lower gid but put it second in storage, so the (gid-ordered)
  // pair does not coincide with insertion order.
  p.add_owned(1, Vec3(R2 + 0.5 * gap, 0, 0), R2, rho);
  p.v[p.add_owned(0, Vec3(-(R1 + 0.5 * gap), 0, 0), R1, rho)] = Vec3(v0, 0, 0);
  e.initialize();

  REQUIRE(e.pairs().size() == 1);
  // The stiffness is a closed-form product/quotient: only round-off (a few ulp) is allowed.
  CHECK(e.pairs().kn[0] == Approx(kn).epsilon(1e-12));
  CHECK(e.pairs().ks[0] == Approx(kn / kratio).epsilon(1e-12));

  const ImpactRecord rec = run_impact(e, 5000);
  REQUIRE(rec.separated);
  // The duration proves the listed stiffness is the one the force law uses (1.5 dt, header).
  CHECK(std::abs(rec.steps_in_contact * dt - tc) <= 1.5 * dt);

  // 1-D elastic collision with the target at rest:
  //   v1' = (m1 - m2)/(m1 + m2) v0,  v2' = 2 m1/(m1 + m2) v0.
  // Momentum is exact; the relative speed is within (w dt)^2/4 of v0, and each velocity
  // carries a share m_other/(m1+m2) < 1 of that error: tolerance (w dt)^2/4 * v0 absolute.
  const auto& q = e.particles();
  const std::size_t a = index_of(q, 0), b = index_of(q, 1);
  const double tol = 0.25 * wdt * wdt * v0;
  CHECK(std::abs(q.v[a].x() - (m1 - m2) / (m1 + m2) * v0) <= tol);
  CHECK(std::abs(q.v[b].x() - 2.0 * m1 / (m1 + m2) * v0) <= tol);
  CHECK(std::abs(test::linear_momentum(q).x() - m1 * v0) <= 1e-12 * m1 * v0);
}

TEST_CASE("oblique impact with friction: momentum, angular momentum, Coulomb impulse", "[impact][contact][friction]") {
  const double R = 1.0e-3, rho = 2650.0, kn = 1.0e6, mu = 0.3;
  const double m = test::sphere_mass(R, rho);
  const double I = 0.4 * m * R * R;
  const double meff = 0.5 * m;
  const double w = std::sqrt(kn / meff);
  const double dt = kPi / w / 50.0;
  const double wdt = w * dt;

  EngineSettings s = base_settings();
  s.contact.fric = mu;
  s.dt = dt;
  Engine e(Comm::world(), s);
  auto& p = e.particles();
  // Centres offset in z (impact parameter 0.4 R), gap 2 um along the line of centres.
  const double gap = 2.0e-6, b = 0.4 * R, d0 = 2.0 * R + gap;
  const double a = 0.5 * std::sqrt(d0 * d0 - b * b);
  const Vec3 xA(-a, 0, -0.5 * b), xB(a, 0, 0.5 * b);
  const Vec3 vA(0.01, 0.03, 0.0), vB(-0.01, -0.03, 0.0);
  const Vec3 wA(0.0, 0.0, 5.0), wB(0.0, 2.0, 0.0);
  {
    const std::size_t i = p.add_owned(0, xA, R, rho);
    p.v[i] = vA;
    p.w[i] = wA;
    const std::size_t j = p.add_owned(1, xB, R, rho);
    p.v[j] = vB;
    p.w[j] = wB;
  }
  const double ke0 = test::kinetic_energy(p);
  const Vec3 P0 = test::linear_momentum(p);
  const Vec3 L0 = test::angular_momentum(p);

  // Normal and sliding velocity at first touch.  The centres fly freely until then and the
  // tangential motion turns the line of centres by ~ |v_t| gap / (|v_n| 2R) ~ 3e-3 rad, which
  // changes v_n by ~1 %: solve |r0 + u t| = 2R for the touching time instead of using r0.
  const Vec3 r0 = xB - xA, u = vB - vA;
  const double qa = u.squaredNorm(), qb = 2.0 * r0.dot(u), qc = r0.squaredNorm() - 4.0 * R * R;
  const double t_touch = (-qb - std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  REQUIRE(t_touch > 0.0);
  const Vec3 n0 = (r0 + u * t_touch).normalized();
  const Vec3 vrel = (vB + wB.cross(-R * n0)) - (vA + wA.cross(R * n0));
  const double vn = vrel.dot(n0);
  const Vec3 vs0 = vrel - vn * n0;
  REQUIRE(vn < 0.0);  // approaching
  // Gross sliding throughout the contact: the sliding speed drops by 7 mu J_n / m
  // (equal solid spheres, J_n = 2 m_eff |vn| = m |vn|), so it must exceed 7 mu |vn|.
  REQUIRE(vs0.norm() > 1.2 * 7.0 * mu * std::abs(vn));

  e.initialize();
  REQUIRE(e.pairs().size() == 1);
  const ImpactRecord rec = run_impact(e, 5000);
  REQUIRE(rec.separated);
  const auto& q = e.particles();

  // Linear momentum: the pair force is applied as +fc / -fc, so only round-off remains
  // (~100 steps x 1e-16 relative).
  const double pscale = m * vA.norm();
  CHECK((test::linear_momentum(q) - P0).norm() <= 1e-12 * pscale);

  // Angular momentum about the origin, L = sum m x x v + I w.  With half-step velocities,
  // x_{n+1} x v_{n+1/2} = x_n x v_{n+1/2}, so L changes per step by dt sum (x_n x F + T);
  // the torques use arms to the same contact point, so that sum is zero: L is conserved
  // exactly up to round-off.  Scale m |x| |v| ~ m R |v|; tolerance 1e-11 of it.
  const double lscale = m * R * vA.norm() + I * wA.norm();
  CHECK((test::angular_momentum(q) - L0).norm() <= 1e-11 * lscale);

  // Impulse on B.  The normal turns by about |vs| t_c / (2R) ~ 2e-4 rad during the contact,
  // so decomposing on the normal at first touch, n0, mixes the components by that angle.
  const std::size_t ib = index_of(q, 1);
  const Vec3 J = m * (q.v[ib] - vB);
  const double Jn = J.dot(n0);
  const Vec3 Jt = J - Jn * n0;
  // Normal impulse 2 m_eff |vn| (restitution 1): relative speed error (w dt)^2/4 (header of
  // test_two_particle_impact), plus 1e-3 for the normal rotation (mu * angle ~ 6e-5).
  CHECK(Jn == Approx(2.0 * meff * std::abs(vn)).epsilon(0.25 * wdt * wdt + 1e-3));
  // Coulomb: in gross sliding |F_s| = mu F_n at every step, so |J_t| = mu J_n.  Error from
  // the normal rotation is angle/mu ~ 1e-3: tolerance 1 %.
  CHECK(Jt.norm() == Approx(mu * Jn).epsilon(0.01));
  // The friction impulse opposes the initial sliding direction (sliding keeps its direction
  // for spheres in gross sliding): cosine within 1e-3 of -1.
  CHECK(Jt.normalized().dot(vs0.normalized()) < -0.999);

  // Energy: frictional work in gross sliding with v_s(J) = v_s0 - 7 mu J/m:
  //   W = mu (v_s0 J_n - 3.5 mu J_n^2 / m).
  // KE_after = KE_0 - W.  Tolerances: the normal leapfrog error (w dt)^2/2 of the normal
  // kinetic energy (~0.002 * 1/2 m_eff vn^2), plus the discrete slip work: a leapfrog
  // (second-order) sum over ~50 steps whose end steps carry F_n <= kn |vn| dt, i.e. an error
  // O((w dt)^2) ~ 4e-3 of W; tolerance 1 % of W (a model error, e.g. friction acting on the
  // centre only without the torque, changes W by tens of %).
  const double jn_exact = 2.0 * meff * std::abs(vn);
  const double W = mu * (vs0.norm() * jn_exact - 3.5 * mu * jn_exact * jn_exact / m);
  const double ke1 = test::kinetic_energy(q);
  CHECK(ke1 < ke0);
  CHECK(std::abs((ke0 - ke1) - W) <= 0.01 * W + 0.5 * wdt * wdt * 0.5 * meff * vn * vn);
}
