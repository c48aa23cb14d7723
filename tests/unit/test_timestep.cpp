// Timestep (physics.md §3.3, §11.2): leapfrog stability of a single linear spring, and the
// critical-timestep estimate for a known configuration.
//
// Leapfrog on m u'' = -k u:  u_{n+1} - 2 c u_n + u_{n-1} = 0 with c = 1 - (w dt)^2 / 2,
// w = sqrt(k/m).  For w dt < 2 (|c| < 1) the solution is u_n = A cos(n theta + phi) with
// cos theta = c and the exact invariant A^2 = (u_n^2 + u_{n+1}^2 - 2 c u_n u_{n+1}) / sin^2 theta.
// For w dt > 2 (c < -1) the roots are real, lambda = c -+ sqrt(c^2 - 1), and the dominant one
// has |lambda| > 1: |u_{n+1} / u_n| -> |lambda| (the other mode decays like lambda^-2n).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/neighbor_build.hpp"
#include "core/timestep.hpp"
#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;

namespace {

// A sphere squeezed between two parallel plane walls, each overlapping it by delta0: for
// |u| < delta0 the net force is -2 kn u exactly (both no-tension springs stay compressed),
// i.e. one linear spring of stiffness k = 2 kn "attaching" the particle.
struct Spring {
  double R = 1.0e-3, rho = 2650.0, kn = 1.0e6, delta0 = 2.0e-5;
  double beta = 0.0;  // normal dashpot ratio of each wall contact
  double m() const { return test::sphere_mass(R, rho); }
  double k() const { return 2.0 * kn; }
  double limit() const { return 2.0 * std::sqrt(m() / k()); }

  // Returns u_n (displacement from equilibrium) after each of `steps` steps.
  std::vector<double> run(double dt, double u0, long steps) const {
    EngineSettings s;
    s.contact.use_emod = false;
    s.contact.kn = kn;
    s.contact.ks = kn;
    s.contact.fric = 0.0;
    s.contact.beta_n = beta;
    s.dt = dt;
    s.skin = 1.0e-4;
    s.domain.lo = Vec3(-0.01, -0.01, -0.01);
    s.domain.hi = Vec3(0.01, 0.01, 0.01);
    Engine e(Comm::world(), s);
    Wall lower, upper;
    lower.shape = PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()};
    upper.shape = PlaneWall{Vec3(0, 0, 2.0 * R - 2.0 * delta0), -Vec3::UnitZ(), Vec3::Zero()};
    e.walls() = {lower, upper};
    const double z_eq = R - delta0;
    e.particles().add_owned(0, Vec3(0, 0, z_eq + u0), R, rho);
    e.initialize();
    REQUIRE(e.wall_pairs().size() == 2);
    std::vector<double> u;
    u.reserve(steps);
    for (long n = 0; n < steps; ++n) {
      e.step();
      u.push_back(e.particles().x[0].z() - z_eq);
    }
    return u;
  }
};

}  // namespace

TEST_CASE("leapfrog spring: bounded just below dt = 2 sqrt(m/k)", "[timestep][stability]") {
  const Spring sp;
  const double dt = 0.99 * sp.limit();
  const double wdt = std::sqrt(sp.k() / sp.m()) * dt;  // 1.98
  const double c = 1.0 - 0.5 * wdt * wdt;
  const double s2 = 1.0 - c * c;
  const double u0 = 1.0e-6;
  const std::vector<double> u = sp.run(dt, u0, 20000);
  // The engine moves first (v = 0: u_1 = u0), then u_2 = u0 (1 - (w dt)^2): this pins the
  // stiffness of the spring the engine integrates (round-off of the 1e-3 m coordinates is
  // 2e-19 m against 1e-6 m: 1e-9 relative is generous).
  REQUIRE(u[0] == Approx(u0).epsilon(1e-9));
  REQUIRE(u[1] == Approx(u0 * (1.0 - wdt * wdt)).epsilon(1e-9));
  // Analytic amplitude of the discrete solution, ~7.1 u0 (< delta0: the springs stay closed).
  const double A = std::sqrt((u[0] * u[0] + u[1] * u[1] - 2.0 * c * u[0] * u[1]) / s2);
  REQUIRE(A < sp.delta0);
  double umax = 0.0;
  for (double x : u) umax = std::max(umax, std::abs(x));
  // Bounded: never beyond the invariant amplitude (1e-6 relative covers round-off of
  // 2e4 steps).  And the samples do come close to it (theta/2pi is irrational-looking, so
  // 2e4 samples of the cosine reach within 1 % of its peak): the check is not vacuous.
  CHECK(umax <= A * (1.0 + 1e-6));
  CHECK(umax >= 0.99 * A);
  CHECK(std::isfinite(u.back()));
}

TEST_CASE("leapfrog spring: blows up just above dt = 2 sqrt(m/k) at the predicted rate", "[timestep][stability]") {
  const Spring sp;
  const double dt = 1.01 * sp.limit();
  const double wdt = std::sqrt(sp.k() / sp.m()) * dt;          // 2.02
  const double c = 1.0 - 0.5 * wdt * wdt;                      // -1.0402
  const double lambda = std::abs(c - std::sqrt(c * c - 1.0));  // 1.327
  // Start from a tiny perturbation so 40 steps of growth (x 8e4) stay inside the linear
  // range |u| < delta0 (2e-5 m).
  const double u0 = 1.0e-12;
  const std::vector<double> u = sp.run(dt, u0, 40);
  REQUIRE(std::abs(u.back()) < sp.delta0);
  // Grows without bound: after 40 steps, more than 1e4 times the perturbation.
  CHECK(std::abs(u.back()) > 1.0e4 * u0);
  // Growth per step equals |lambda|: the decaying mode is ~lambda^-50 ~ 1e-6 of the growing
  // one after 25 steps; round-off (2e-19 m on |u| > 1e-9 m) is 1e-10: tolerance 1e-4.
  for (std::size_t n = 25; n + 1 < u.size(); ++n) {
    INFO("step " << n);
    CHECK(u[n + 1] / u[n] == Approx(-lambda).epsilon(1e-4));
  }
}

// Leapfrog with the normal dashpot evaluated on the half-step velocity v_{n-1/2} (what the
// engine has when forces are computed):
//   u_{n+1} = (2 - a - b) u_n - (1 - b) u_{n-1},  a = (w dt)^2,  b = c dt / m,
// stable iff a + 2 b < 4 (and b < 2), i.e. w dt < 2 (sqrt(1 + beta^2) - beta) with
// beta = c / (2 sqrt(m k)): the PFC dashpot correction of physics.md §4.4.  Near the limit
// both roots are real and the dominant one, lambda_1 (close to -1), sets |u_{n+1}/u_n|.
TEST_CASE("leapfrog spring with dashpot: stability limit 2 sqrt(m/k) (sqrt(1+b^2) - b)",
          "[timestep][stability][dashpot]") {
  Spring sp;
  sp.beta = 0.3;
  // Two wall contacts, each c = 2 beta sqrt(m kn); total c = 4 beta sqrt(m kn), k = 2 kn:
  // effective ratio beta_eff = c / (2 sqrt(m k)) = sqrt(2) beta.
  const double m = sp.m(), k = sp.k();
  const double c = 4.0 * sp.beta * std::sqrt(m * sp.kn);
  const double beta_eff = c / (2.0 * std::sqrt(m * k));
  REQUIRE(beta_eff == Approx(std::sqrt(2.0) * sp.beta));
  const double limit = sp.limit() * (std::sqrt(1.0 + beta_eff * beta_eff) - beta_eff);
  for (double factor : {0.99, 1.01}) {
    INFO("dt / limit = " << factor);
    const double dt = factor * limit;
    const double a = k / m * dt * dt, b = c * dt / m;
    const double p1 = 2.0 - a - b, p0 = 1.0 - b;
    const double disc = p1 * p1 - 4.0 * p0;
    REQUIRE(disc > 0.0);
    const double lambda1 = 0.5 * (p1 - std::sqrt(disc));  // dominant root, ~ -1
    const double lambda2 = p0 / lambda1;
    REQUIRE(std::abs(lambda2) < 0.2 * std::abs(lambda1));
    // Growing case: tiny start so 200 steps of growth (x 2e4) stay in the linear range.
    // Decaying case: larger start so |u| stays >= 3e-12 m, far above the 2e-19 m round-off.
    const double u0 = factor < 1.0 ? 1.0e-7 : 1.0e-12;
    const std::vector<double> u = sp.run(dt, u0, 200);
    // Ratio test after 50 steps: the subdominant mode is (lambda2/lambda1)^50 < 1e-30 of the
    // dominant one; round-off (2e-19 m against |u| >= 1e-12 m) is < 1e-6.  Tolerance 1e-3.
    for (std::size_t n = 50; n + 1 < u.size(); n += 25) {
      INFO("step " << n);
      CHECK(u[n + 1] / u[n] == Approx(lambda1).epsilon(1e-3));
    }
    if (factor < 1.0) {
      CHECK(std::abs(u.back()) < 1e-3 * u0);  // |lambda1|^200 = 0.95^200 ~ 3e-5: decays
    } else {
      CHECK(std::abs(u.back()) > 1e3 * u0);   // 1.05^200 ~ 2e4: grows
      CHECK(std::abs(u.back()) < sp.delta0);  // ... still in the linear (two-contact) range
    }
  }
}

namespace {

struct Expected {
  double formula;  // min over particles of min(sqrt(m / sum max(kn,ks)), sqrt(I / sum ks r^2))
  double pfc_dof;  // PFC per-degree-of-freedom estimate (physics.md §11.2), arm = R
};

// The configuration below: A (r = 1 mm, origin) with candidate contacts to B (r = 0.6 mm,
// 50 um gap along +x) and to a floor (30 um gap along -z); C isolated.
Expected expected_dt(double emod, double kratio, double rho) {
  const double rA = 1.0e-3, rB = 0.6e-3;
  const double mA = test::sphere_mass(rA, rho), mB = test::sphere_mass(rB, rho);
  const double IA = 0.4 * mA * rA * rA, IB = 0.4 * mB * rB * rB;
  const double pi = std::numbers::pi;
  const double knAB = pi * rB * rB * emod / (rA + rB), ksAB = knAB / kratio;
  const double knAw = pi * rA * emod, ksAw = knAw / kratio;
  const double ktA = std::max(knAB, ksAB) + std::max(knAw, ksAw);
  const double ktB = std::max(knAB, ksAB);
  const double krA = (ksAB + ksAw) * rA * rA, krB = ksAB * rB * rB;
  Expected e;
  e.formula = std::min({std::sqrt(mA / ktA), std::sqrt(IA / krA), std::sqrt(mB / ktB), std::sqrt(IB / krB)});
  // PFC: k_tran,i = sum kn n_i^2 + ks (1 - n_i^2), k_rot,i = sum ks r^2 (1 - n_i^2), per DOF.
  // A: contact normals +x (B) and -z (floor); B: normal -x.
  const double ktA_dof[3] = {knAB + ksAw, ksAB + ksAw, ksAB + knAw};
  const double krA_dof[3] = {ksAw * rA * rA, (ksAB + ksAw) * rA * rA, ksAB * rA * rA};
  const double ktB_dof[3] = {knAB, ksAB, ksAB};
  const double krB_dof[3] = {0.0, ksAB * rB * rB, ksAB * rB * rB};
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    d = std::min(d, std::sqrt(mA / ktA_dof[i]));
    d = std::min(d, std::sqrt(mB / ktB_dof[i]));
    d = std::min(d, std::sqrt(IA / krA_dof[i]));
    if (krB_dof[i] > 0.0) d = std::min(d, std::sqrt(IB / krB_dof[i]));
  }
  e.pfc_dof = d;
  return e;
}

}  // namespace

TEST_CASE("critical_timestep of a known configuration matches the formula", "[timestep][critical]") {
  const double emod = 1.0e8, rho = 2650.0;
  for (double kratio : {1.0, 4.0, 0.5}) {
    INFO("kratio = " << kratio);
    EngineSettings s;
    s.contact.use_emod = true;
    s.contact.emod = emod;
    s.contact.kratio = kratio;
    s.dt = 0.0;  // automatic
    s.dt_safety = 0.8;
    s.skin = 1.0e-4;
    s.domain.lo = Vec3(-0.01, -0.01, -0.01);
    s.domain.hi = Vec3(0.01, 0.01, 0.01);
    Engine e(Comm::world(), s);
    Wall floor;
    floor.shape = PlaneWall{Vec3(0, 0, -1.03e-3), Vec3::UnitZ(), Vec3::Zero()};
    e.walls().push_back(floor);
    auto& p = e.particles();
    p.add_owned(2, Vec3(5.0e-3, 5.0e-3, 0), 0.8e-3, rho);      // C: no candidate
    p.add_owned(1, Vec3(1.6e-3 + 5.0e-5, 0, 0), 0.6e-3, rho);  // B
    p.add_owned(0, Vec3::Zero(), 1.0e-3, rho);                 // A
    e.initialize();
    REQUIRE(e.pairs().size() == 1);
    REQUIRE(e.wall_pairs().size() == 1);

    const Expected ex = expected_dt(emod, kratio, rho);
    // Closed-form expression of the same quantities: round-off only (1e-12).
    const double crit = critical_timestep(e.particles(), e.pairs(), e.wall_pairs());
    CHECK(crit == Approx(ex.formula).epsilon(1e-12));
    // The engine's automatic step is the safety factor times it (below dt_max = 1e-5 here).
    REQUIRE(ex.formula * s.dt_safety < s.dt_max);
    CHECK(e.dt() == Approx(s.dt_safety * ex.formula).epsilon(1e-12));
    // The estimate is conservative with respect to PFC's per-DOF one (it sums max(kn, ks)
    // over all directions), never larger.
    CHECK(crit <= ex.pfc_dof * (1.0 + 1e-12));
  }
}

TEST_CASE("automatic timestep without any candidate contact is dt_max", "[timestep][critical]") {
  EngineSettings s;
  s.dt = 0.0;
  s.dt_max = 3.0e-6;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  Engine e(Comm::world(), s);
  e.particles().add_owned(0, Vec3::Zero(), 1.0e-3, 2650.0);
  e.particles().add_owned(1, Vec3(5.0e-3, 0, 0), 1.0e-3, 2650.0);
  e.initialize();
  REQUIRE(e.pairs().size() == 0);
  // No stiffness anywhere: critical_timestep is +inf and the cap applies exactly.
  CHECK(std::isinf(critical_timestep(e.particles(), e.pairs(), e.wall_pairs())));
  CHECK(e.dt() == s.dt_max);
}

// physics.md §4.4 and §11.2: with dashpots the stiffness used for the critical timestep is
// raised by 1/(sqrt(1+beta^2) - beta)^2, i.e. the critical step shrinks by
// (sqrt(1+beta^2) - beta) (derived in the dashpot stability test above). Engine::rebuild
// applies that factor before dt_safety.
TEST_CASE("automatic timestep includes the dashpot correction of physics.md 4.4", "[timestep][critical][dashpot]") {
  const double emod = 1.0e8, rho = 2650.0, beta = 0.5;
  EngineSettings s;
  s.contact.use_emod = true;
  s.contact.emod = emod;
  s.contact.kratio = 1.0;
  s.contact.beta_n = beta;
  s.contact.beta_s = beta;
  s.dt = 0.0;
  s.dt_safety = 0.8;
  s.skin = 1.0e-4;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  Engine e(Comm::world(), s);
  Wall floor;
  floor.shape = PlaneWall{Vec3(0, 0, -1.03e-3), Vec3::UnitZ(), Vec3::Zero()};
  e.walls().push_back(floor);
  auto& p = e.particles();
  p.add_owned(2, Vec3(5.0e-3, 5.0e-3, 0), 0.8e-3, rho);
  p.add_owned(1, Vec3(1.6e-3 + 5.0e-5, 0, 0), 0.6e-3, rho);
  p.add_owned(0, Vec3::Zero(), 1.0e-3, rho);
  e.initialize();
  REQUIRE(e.pairs().size() == 1);
  // Every stiffness scaled by 1/f^2 scales every sqrt(m/k) by f (closed form: 1e-12).
  const double f = std::sqrt(1.0 + beta * beta) - beta;
  CHECK(e.dt() == Approx(s.dt_safety * f * expected_dt(emod, 1.0, rho).formula).epsilon(1e-12));
}
