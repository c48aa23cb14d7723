// Energy conservation of an undamped, elastic bonded lattice (physics.md §4.5, §15.7 test 4).
//
// A 4x4x4 simple-cubic block of equal balls (R = 1 mm), every neighbour pair bonded, no
// gravity. The balls start pre-compressed (spacing 2R - delta0, delta0 = 1e-3 R) so that
// every linear contact stays closed throughout: with the linear springs always engaged and
// friction high enough that nothing slips (both checked at every step), each contact is a
// pair of linear springs (linear part + bond) and the block is a linear elastic system to
// first order in the displacements (amplitude u ~ 5e-8 m, u/d ~ 2.5e-5).
//  * Main test: six rigid walls hold the block in exact static equilibrium (linear springs
//    compressed, bonds unstressed); random translational and angular velocities start a
//    free vibration.
//  *  test: the free block, relaxed (damped) to its self-equilibrated state in
//    which the bonds carry the locked-in linear forces in tension, then the same vibration.
//
// Energy: E = kinetic + bond strain + linear strain (ball-ball and ball-wall), with (§4.5)
//   bond:   1/2 [Fn^2/(kn_b A) + |Fs|^2/(ks_b A) + Mt^2/(ks_b J) + |Mb|^2/(kn_b I)]
//   linear: 1/2 [Fn^2/kn + |Fs|^2/ks].
// Leapfrog facts (x_n positions, v_{n+1/2} half-step velocities, F_n = F(x_n)):
//  * For a linear system M x'' = -K x the scheme conserves exactly
//      Q_n = sum 1/2 m v_{n+1/2}^2 - (dt/2) v_{n+1/2} . F_n + U(x_n)
//    (= 1/2 m v_{n+1/2}^2 + 1/2 k x_n x_{n+1} for one spring; likewise with I, w and the
//    torque for rotations). Q can change only through the nonlinearity, of relative size
//    ~u/d = 2.5e-5 (observed 4e-5, most of it the bond-normal ratchet of the  test,
//    here acting on vibration-level bond forces); bound used: 2e-4 of the vibration energy.
//  * The energy at synchronised velocities v_n = v_{n+1/2} - F_n dt/(2m) exceeds Q_n by
//    dt^2/8 sum (|F|^2/m + |T|^2/I) >= 0, i.e. by up to (w dt)^2/4 of a mode's energy: a
//    bounded oscillation, not a drift. At dt = 0.5 dt_crit (w_max dt <= 1) it reaches ~2 %
//    of the vibration energy; averaged over windows of many periods it must not drift:
//    bound 1e-3 of the vibration energy between the first and the last window.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.hpp"
#include "core/timestep.hpp"
#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;

namespace {

constexpr double kPi = std::numbers::pi;

struct Energies {
  double kin_half = 0;  // kinetic energy of the half-step velocities
  double vdotf = 0;     // sum v_{n+1/2} . F_n + w_{n+1/2} . T_n
  double f2m = 0;       // sum |F|^2/m + |T|^2/I
  double bond = 0, linear = 0;
  double potential() const { return bond + linear; }
  // Leapfrog invariant (header).
  double q(double dt) const { return kin_half - 0.5 * dt * vdotf + potential(); }
  // Energy with synchronised velocities: KE(v_n) + U = Q + dt^2/8 sum |F|^2/m.
  double e(double dt) const { return q(dt) + dt * dt / 8.0 * f2m; }
};

struct Premise {
  bool all_closed = true;  // every listed pair and wall contact overlaps (linear part engaged)
  bool no_slip = true;     // |Fs| < mu Fn everywhere
  bool all_bonded = true;
};

void linear_energy(const ContactState& s, double kn, double ks, double mu, Energies& en, Premise& pr) {
  if (!(s.fn > 0.0)) pr.all_closed = false;
  if (s.fs.norm() >= mu * s.fn) pr.no_slip = false;
  en.linear += 0.5 * (s.fn * s.fn / kn + s.fs.squaredNorm() / ks);
}

Energies energies(const Engine& e, double mu, Premise& pr) {
  Energies en;
  const auto& p = e.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    en.kin_half += 0.5 * p.m[i] * p.v[i].squaredNorm() + 0.5 * p.inertia[i] * p.w[i].squaredNorm();
    en.vdotf += p.v[i].dot(p.f[i]) + p.w[i].dot(p.t[i]);
    en.f2m += p.f[i].squaredNorm() / p.m[i] + p.t[i].squaredNorm() / p.inertia[i];
  }
  const auto& pl = e.pairs();
  for (std::size_t k = 0; k < pl.size(); ++k) {
    linear_energy(pl.state[k], pl.kn[k], pl.ks[k], mu, en, pr);
    if (pl.bond[k] < 0) {
      pr.all_bonded = false;
      continue;
    }
    const BondState& b = pl.bonds[pl.bond[k]];
    const double A = b.area(), I = b.inertia(), J = b.polar();
    en.bond += 0.5 * (b.fn * b.fn / (b.kn * A) + b.fs.squaredNorm() / (b.ks * A) + b.mt * b.mt / (b.ks * J) +
                      b.mb.squaredNorm() / (b.kn * I));
  }
  const auto& wl = e.wall_pairs();
  for (std::size_t k = 0; k < wl.size(); ++k) linear_energy(wl.state[k], wl.kn[k], wl.ks[k], mu, en, pr);
  return en;
}

struct Outcome {
  double dt = 0, e_vib = 0, max_dq = 0, max_excess = 0, drift = 0, ratchet = 0, max_bond_fn0 = 0;
  Premise pr;
  bool broke = false;
};

// confined = true: rigid walls hold the pre-compressed block in exact equilibrium with
// unstressed bonds. confined = false: the free block relaxes (damped) to its
// self-equilibrated state, in which the bonds carry the locked-in linear forces in tension.
Outcome run_lattice(bool confined) {
  const int n_side = 4;
  const double r = 1e-3, rho = 2650.0, delta0 = 2e-6;  // pre-overlap 1e-3 R
  const double a = 2 * r - delta0, mu = 10.0;
  EngineSettings s;
  s.contact.use_emod = true;
  s.contact.emod = 2e8;  // linear kn = 0.2 kn_b A
  s.contact.kratio = 1.5;
  s.contact.fric = mu;  // no slip (checked)
  s.motion.gravity = Vec3::Zero();
  s.motion.local_damping = confined ? 0.0 : 0.7;  // relaxation phase of the free block
  s.skin = 1e-4;
  s.dt = 1e-9;  // placeholder, replaced by 0.5 dt_crit before anything moves
  s.domain.lo = Vec3::Constant(-2 * r);
  s.domain.hi = Vec3::Constant(n_side * a + 2 * r);
  s.bond_law.mcf = 1.0;
  s.bond_law.tan_phi = std::tan(30.0 * kPi / 180.0);
  Engine e(Comm::world(), s);
  if (confined) {
    // Wall planes overlap the outer balls by delta0/2: a ball-wall contact has kn_w = pi R E*
    // = 2 kn, so it pushes with kn delta0, the ball-ball force: every ball is in equilibrium.
    const double lo = -r + 0.5 * delta0, hi = (n_side - 1) * a + r - 0.5 * delta0;
    for (int d = 0; d < 3; ++d) {
      const Vec3 u = Vec3::Unit(d);
      e.walls().push_back(Wall::make("lo", PlaneWall{lo * u, u, Vec3::Zero()}, mu));
      e.walls().push_back(Wall::make("hi", PlaneWall{hi * u, -u, Vec3::Zero()}, mu));
    }
  }
  auto& p = e.particles();
  long g = 0;
  for (int k = 0; k < n_side; ++k)
    for (int j = 0; j < n_side; ++j)
      for (int i = 0; i < n_side; ++i) p.add_owned(g++, a * Vec3(i, j, k), r, rho);
  e.initialize();
  BondParams bp;
  bp.emod = 1e9;
  bp.kratio = 2.0;
  bp.rsd = 0.0;
  bp.ten = bp.coh = 1e15;  // elastic: nothing may break
  bp.mode = ThetaMode::kRadiusMultiplier;
  bp.theta = 1.0;
  bp.gap = 0.0;
  const long n_pairs = 3L * n_side * n_side * (n_side - 1);        // 144 axis neighbours
  REQUIRE(e.pairs().size() == static_cast<std::size_t>(n_pairs));  // diagonals are 2.8 R apart
  REQUIRE(e.install_bonds(bp) == n_pairs);
  if (confined) REQUIRE(e.wall_pairs().size() == static_cast<std::size_t>(6 * n_side * n_side));
  Outcome out;
  out.dt = 0.5 * critical_timestep(e.particles(), e.pairs(), e.wall_pairs());
  const double dt = out.dt;
  e.set_timestep(dt);  // a rebuild applies dt from the next step; v = 0 so the stale-dt move is null

  if (confined) {
    e.step();
    // Exact static equilibrium (round-off): the largest unbalanced force is ~1e-16 of kn delta0.
    const auto& q = e.particles();
    const double kn = s.contact.normal_stiffness(r, r);
    double fmax = 0;
    for (std::size_t i = 0; i < q.n_owned; ++i) fmax = std::max(fmax, q.f[i].norm());
    REQUIRE(fmax <= 1e-9 * kn * delta0);
  } else {
    e.run(6000);  // relax to the self-equilibrated state
    MotionParams free = e.settings().motion;
    free.local_damping = 0.0;
    e.set_motion(free);
  }
  for (const BondState& b : e.pairs().bonds) out.max_bond_fn0 = std::max(out.max_bond_fn0, std::abs(b.fn));
  // Random velocities: displacement amplitude ~ v0/w ~ 5e-8 m << overlap 1.7e-6 m.
  const double v0 = 0.02;
  {
    auto& q = e.particles();
    for (std::size_t i = 0; i < q.n_owned; ++i) {
      const auto u = static_cast<std::uint64_t>(q.gid[i]);
      for (int d = 0; d < 3; ++d) {
        q.v[i][d] += v0 * (2 * rng::uniform(11, u, d) - 1);
        q.w[i][d] += v0 / r * (2 * rng::uniform(11, u, 3 + d) - 1);
      }
    }
  }
  const Energies en0 = energies(e, mu, out.pr);
  const double q0 = en0.q(dt);
  // Vibration energy: the added kinetic energy (the damped residual of the free block is
  // far smaller; the confined block starts at rest in equilibrium).
  out.e_vib = en0.kin_half;
  REQUIRE(out.e_vib > 0.0);

  // Diagnostic: work of the bond normal forces on the difference between the increment the
  // bond law registers, dx . n_new, and the true change of the centre distance.
  std::vector<Vec3> xold(static_cast<std::size_t>(g));
  const auto remember = [&] {
    const auto& q = e.particles();
    for (std::size_t i = 0; i < q.n_owned; ++i) xold[q.gid[i]] = q.x[i];
  };
  remember();
  // Run time: a single contact's period 2 pi sqrt(m/(kn + kn_b A)) is ~40 steps and the
  // slowest modes of the 4-ball block (shear/bending) are a few times slower; 40000 steps
  // cover > 20 periods of any of them.
  const long n_steps = 40000, window = 4000;
  double e_first = 0.0, e_last = 0.0;
  for (long k = 1; k <= n_steps; ++k) {
    e.step();
    const Energies en = energies(e, mu, out.pr);
    const double qk = en.q(dt), ek = en.e(dt);
    out.max_dq = std::max(out.max_dq, std::abs(qk - q0));
    out.max_excess = std::max(out.max_excess, ek - qk);  // dt^2/8 sum |F|^2/m
    if (k <= window) e_first += ek / window;
    if (k > n_steps - window) e_last += ek / window;
    const auto& q = e.particles();
    const auto& pl = e.pairs();
    for (std::size_t i = 0; i < q.n_owned; ++i)
      for (std::uint32_t kk = pl.offset[i]; kk < pl.offset[i + 1]; ++kk) {
        const std::uint32_t j = pl.j[kk];
        const Vec3 rn = q.x[j] - q.x[i], ro = xold[q.gid[j]] - xold[q.gid[i]];
        const double registered = (rn - ro).dot(rn.normalized()), true_change = rn.norm() - ro.norm();
        out.ratchet += -pl.bonds[pl.bond[kk]].fn * (registered - true_change);
      }
    remember();
  }
  out.drift = e_last - e_first;
  out.broke = !e.take_breaks().empty();
  return out;
}

}  // namespace

TEST_CASE("undamped bonded lattice between rigid walls conserves kinetic + bond + linear strain energy",
          "[bond][energy]") {
  const Outcome o = run_lattice(true);
  INFO("dt " << o.dt << ", E_vib " << o.e_vib << ", max|dQ|/E_vib " << o.max_dq / o.e_vib << ", max(E-Q)/E_vib "
             << o.max_excess / o.e_vib << ", window drift " << o.drift / o.e_vib << ", ratchet "
             << o.ratchet / o.e_vib);
  REQUIRE(o.pr.all_closed);
  REQUIRE(o.pr.no_slip);
  REQUIRE(o.pr.all_bonded);
  CHECK_FALSE(o.broke);
  CHECK(o.max_bond_fn0 == 0.0);  // the bonds start unstressed
  // Leapfrog invariant: changes only through the nonlinearity (header). Bound 2e-4.
  CHECK(o.max_dq <= 2e-4 * o.e_vib);
  // Window-averaged synchronised energy: drift < 1e-3 of the vibration energy.
  CHECK(std::abs(o.drift) <= 1e-3 * o.e_vib);
  // Not vacuous: at dt = 0.5 dt_crit the uncorrected energy oscillates by > 0.1 %.
  CHECK(o.max_excess > 1e-3 * o.e_vib);
}

TEST_CASE("undamped self-stressed bonded lattice conserves energy", "[bond][energy]") {
  // Regression for a fixed bug (core/contact_forces.cpp now feeds the centre-distance change,
  // to second order in the step, as the normal increment; before: update_bond `b.fn -= b.kn * A * ddn` with
  // ddn = dd . n, n the end-of-step normal): the normal increment registered by the bond,
  // dx . n_new, exceeds the true change of the centre distance by |dx_t|^2 / (2 d) at every
  // step with a tangential relative motion dx_t (a rigid rotation by alpha registers an
  // extension d alpha^2 / 2 per step although d is constant). A bond carrying a force F
  // thus gains energy F |dx_t|^2 / (2d) per step and drifts toward tension: the drift is
  // first order in dt (halving dt halves it). Here the bonds hold the locked-in linear forces
  // of the free block (~0.5 N each) and the vibration energy grows by ~11 % in 40000 steps;
  // the diagnostic `ratchet` (that work, summed) equals the change of Q to 1e-4.
  // Fix: split the increment with the mid-step normal, n_mid = normalize(n_old + n_new)
  // (n_old from x - v dt), for which dx . n_mid equals the change of distance to third
  // order, or carry the bond normal force in total form, Fn = -kn_b A (d - d_install).
  const Outcome o = run_lattice(false);
  INFO("dt " << o.dt << ", E_vib " << o.e_vib << ", max|dQ|/E_vib " << o.max_dq / o.e_vib << ", max(E-Q)/E_vib "
             << o.max_excess / o.e_vib << ", window drift " << o.drift / o.e_vib << ", ratchet "
             << o.ratchet / o.e_vib);
  REQUIRE(o.pr.all_closed);
  REQUIRE(o.pr.no_slip);
  REQUIRE(o.pr.all_bonded);
  CHECK(o.max_bond_fn0 > 0.1);  // premise: the bonds do carry the locked-in forces
  CHECK(o.max_dq <= 2e-4 * o.e_vib);
  CHECK(std::abs(o.drift) <= 1e-3 * o.e_vib);
}
