// Cantilever chain of bonded balls under its own weight (physics.md §15.7 test 3).
//
// N equal balls of radius R in a straight line along x, centres 2R apart, every contact
// bonded with lambda = 1; ball 0 is clamped (kFixedVelocity, v = w = 0). Gravity g along -y
// loads the free balls with P_j = m_j g. Local damping 0.7 brings the chain to rest.
//
// Exact discrete solution (small deflections; the linear part is switched off so the chain
// is a pure bond beam). Node k at x_k = 2R k, deflection y_k, rotation phi_k about z. The bond
// e between balls e and e+1 acts at the contact point x_c = x_e + R as
//   a shear spring  K_s = ks_b A on the contact-point slip (y_{e+1} - R phi_{e+1}) - (y_e + R phi_e),
//   a bending spring K_b = kn_b I on phi_{e+1} - phi_e.
// The chain is statically determinate: the bond e carries the shear V_e = sum_{j>e} P_j and
// the bending moment M_e = sum_{j>e} P_j (x_j - x_c). Hence, from y_0 = phi_0 = 0,
//   phi_{e+1} = phi_e - M_e / K_b,   y_{e+1} = y_e + R (phi_e + phi_{e+1}) - V_e / K_s.
// Continuum comparison: a Timoshenko cantilever clamped at x = 0 with EI = E_b I
// (kn_b = E_b / 2R, so K_b = EI / L with L = 2R) and kappa G A = K_s L, point loads P_j at
// a_j = x_j, tip at l = x_{N-1}:
//   y_tip = -sum_j P_j [ a_j^2 (3 l - a_j) / (6 EI) + a_j / (kappa G A) ].
// The recursion sums the rotation exactly (the moment is linear between loads, the midpoint
// rule is exact) and the deflection by the trapezoidal rule, whose error for a quadratic
// phi is L^3 phi'' / 12 per segment; summing, the discrete chain is stiffer by exactly
//   delta_trap = sum_j P_j a_j L^2 / (12 EI)   (relative ~ 1/(4 (N-1)^2) = 0.25 % for N = 11),
// comparable to the shear term (0.24 %). Both are checked below.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/timestep.hpp"
#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;
using rockdem::test::index_of;

namespace {

constexpr double kPi = std::numbers::pi;

struct Chain {
  int n = 11;
  double r = 1e-3, rho = 2650.0, g = 9.81, Eb = 1e9, kratio = 1.0;
  double tip_density_factor = 1.0;  // the tip ball may be heavier (a tip-dominated load)
  double L() const { return 2 * r; }
  double knb() const { return Eb / L(); }
  double ksb() const { return knb() / kratio; }
  double A() const { return kPi * r * r; }
  double I() const { return 0.25 * kPi * r * r * r * r; }
  double mass(int k) const { return test::sphere_mass(r, rho) * (k == n - 1 ? tip_density_factor : 1.0); }
  double load(int k) const { return k == 0 ? 0.0 : mass(k) * g; }

  // Exact discrete statics (header): deflections y_k.
  std::vector<double> discrete() const {
    std::vector<double> y(n, 0.0), phi(n, 0.0);
    const double Kb = knb() * I(), Ks = ksb() * A();
    for (int e = 0; e + 1 < n; ++e) {
      const double xc = e * L() + r;
      double V = 0, M = 0;
      for (int j = e + 1; j < n; ++j) {
        V += load(j);
        M += load(j) * (j * L() - xc);
      }
      phi[e + 1] = phi[e] - M / Kb;
      y[e + 1] = y[e] + r * (phi[e] + phi[e + 1]) - V / Ks;
    }
    return y;
  }
  // Continuum tip deflection: Euler-Bernoulli part, Timoshenko shear part, trapezoid term.
  void continuum(double& bending, double& shear, double& trap) const {
    const double EI = Eb * I(), kGA = ksb() * A() * L(), l = (n - 1) * L();
    bending = shear = trap = 0.0;
    for (int j = 1; j < n; ++j) {
      const double a = j * L();
      bending -= load(j) * a * a * (3 * l - a) / (6 * EI);
      shear -= load(j) * a / kGA;
      trap += load(j) * a * L() * L() / (12 * EI);
    }
  }
};

struct Result {
  std::vector<double> y;       // simulated deflections
  std::vector<double> shear;   // |Fs| of bond e
  std::vector<double> moment;  // |Mb| of bond e
  Vec3 support_force, support_torque;
  long steps = 0;
};

Result simulate(const Chain& c) {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 0.0;  // pure bond beam (header)
  s.contact.ks = 0.0;
  s.contact.fric = 0.0;
  s.motion.gravity = Vec3(0, -c.g, 0);
  s.motion.local_damping = 0.7;
  s.skin = 1e-4;
  s.dt = 1e-9;  // placeholder: set from the bonded critical timestep below, before anything moves
  s.domain.lo = Vec3(-3 * c.r, -3 * c.r, -3 * c.r);
  s.domain.hi = Vec3(c.n * c.L() + 3 * c.r, 3 * c.r, 3 * c.r);
  s.bond_law.mcf = 1.0;
  s.bond_law.tan_phi = 0.0;
  Engine e(Comm::world(), s);
  auto& p = e.particles();
  for (int k = 0; k < c.n; ++k) {
    const std::size_t i = p.add_owned(k, Vec3(k * c.L(), 0, 0), c.r,
                                      c.rho * (k == c.n - 1 ? c.tip_density_factor : 1.0));
    if (k == 0) p.flags[i] = kFixedVelocity;
  }
  e.initialize();
  BondParams bp;
  bp.emod = c.Eb;
  bp.kratio = c.kratio;
  bp.rsd = 0.0;
  bp.ten = bp.coh = 1e15;  // unbreakable
  bp.mode = ThetaMode::kRadiusMultiplier;
  bp.theta = 1.0;
  bp.gap = 1e-12;
  REQUIRE(e.install_bonds(bp) == c.n - 1);
  // dt = 0.5 of the bonded critical step (install_bonds does not refresh the engine's dt; the
  // rebuild set_timestep requests applies the fixed value from the first step on, while v = 0).
  e.set_timestep(0.5 * critical_timestep(e.particles(), e.pairs(), e.wall_pairs()));

  Result res;
  const int tip = c.n - 1;
  double y_prev = 0.0;
  // Converge: chunks of 2000 steps until the tip moves by < 1e-10 of its deflection per chunk
  // and the kinetic energy is negligible. Local damping removes a fixed fraction of the
  // oscillation per cycle, so the approach is geometric.
  for (int chunk = 0; chunk < 200; ++chunk) {
    e.run(2000);
    res.steps += 2000;
    const double y = e.particles().x[index_of(e.particles(), tip)].y();
    if (chunk > 2 && std::abs(y - y_prev) < 1e-10 * std::abs(y)) break;
    y_prev = y;
  }
  const auto& q = e.particles();
  res.y.resize(c.n);
  for (int k = 0; k < c.n; ++k) res.y[k] = q.x[index_of(q, k)].y();
  const std::size_t i0 = index_of(q, 0);
  res.support_force = q.f[i0];
  res.support_torque = q.t[i0];
  // Bond forces in gid order of their lower end (one pair per ball, lower gid first).
  res.shear.assign(c.n - 1, 0.0);
  res.moment.assign(c.n - 1, 0.0);
  const auto& pl = e.pairs();
  for (std::size_t i = 0; i < q.n_owned; ++i)
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) {
      REQUIRE(pl.bond[k] >= 0);
      const BondState& b = pl.bonds[pl.bond[k]];
      REQUIRE(q.gid[pl.j[k]] == q.gid[i] + 1);
      res.shear[q.gid[i]] = b.fs.norm();
      res.moment[q.gid[i]] = b.mb.norm();
    }
  return res;
}

void check_chain(const Chain& c) {
  const Result res = simulate(c);
  const std::vector<double> yd = c.discrete();
  const int tip = c.n - 1;
  INFO("steps " << res.steps << ", tip " << res.y[tip] << " discrete " << yd[tip]);
  REQUIRE(res.steps < 400000);  // converged

  // Tolerance: the discrete solution is linear; the chain's rotations (slope ~ y_tip / l,
  // 1e-4 to 5e-4 here) change lengths and moment arms at second order, (y_tip / l)^2
  // relative (observed: 5e-9 and 1.8e-7 for the two loadings, matching (y_tip/l)^2); the
  // damped relaxation stops when the tip moves < 1e-10 per chunk. Hence
  const double slope = std::abs(yd[tip]) / ((c.n - 1) * c.L());
  const double tol = 1e-8 + 3.0 * slope * slope;
  CAPTURE(tol);
  // 1) Simulation vs the exact discrete solution, every node.
  for (int k = 1; k < c.n; ++k) {
    CAPTURE(k);
    CHECK(std::abs(res.y[k] - yd[k]) <= tol * std::abs(yd[tip]));
  }
  // 2) Statics of each bond: shear V_e, bending moment M_e.
  double total = 0, moment0 = 0;
  for (int e = 0; e + 1 < c.n; ++e) {
    double V = 0, M = 0;
    for (int j = e + 1; j < c.n; ++j) {
      V += c.load(j);
      M += c.load(j) * (j * c.L() - (e * c.L() + c.r));
    }
    CAPTURE(e);
    CHECK(res.shear[e] == Approx(V).epsilon(tol));
    CHECK(res.moment[e] == Approx(M).epsilon(tol));
  }
  for (int j = 1; j < c.n; ++j) {
    total += c.load(j);
    moment0 += c.load(j) * j * c.L();
  }
  // 3) The clamp carries the weight of the chain (vector equilibrium: only the relaxation
  //    residual, 1e-8) and its moment about the clamp centre (arms change at second order).
  CHECK(res.support_force.y() == Approx(-total).epsilon(1e-8));
  CHECK(std::abs(res.support_force.x()) <= 1e-8 * total);
  CHECK(res.support_torque.z() == Approx(-moment0).epsilon(tol));

  // 4) Continuum: Timoshenko with the trapezoid term is the discrete answer to round-off;
  //    the simulated tip therefore matches it to tol. The shear and trapezoid terms are each
  //    ~0.2-0.4 % (and of opposite sign, nearly cancelling for the uniform load): check that
  //    each one is resolved, i.e. dropping either is rejected at this precision.
  double eb, sh, trap;
  c.continuum(eb, sh, trap);
  CHECK(yd[tip] == Approx(eb + sh + trap).epsilon(1e-12));
  CHECK(std::abs(res.y[tip] - (eb + sh + trap)) <= tol * std::abs(eb));
  CHECK(std::abs(res.y[tip] - (eb + trap)) > 1e-3 * std::abs(eb));
  CHECK(std::abs(res.y[tip] - (eb + sh)) > 1e-3 * std::abs(eb));
  // ... and beam theory alone (EB + shear) is within 1/(N-1)^2 = 1 %: for these loads, spread
  // along the chain or at the tip, the trapezoid term is 0.26-0.32 % (1/(4 (N-1)^2) for a pure
  // tip load; it would be larger only for loads near the clamp).
  CHECK(std::abs(res.y[tip] - (eb + sh)) <= std::abs(eb) / ((c.n - 1.0) * (c.n - 1.0)));
}

}  // namespace

TEST_CASE("bonded cantilever chain under self-weight: discrete and Timoshenko beam deflection", "[bond][cantilever]") {
  Chain c;
  check_chain(c);
}

TEST_CASE("bonded cantilever chain, heavy tip ball (tip-load dominated), kratio 2", "[bond][cantilever]") {
  Chain c;
  c.tip_density_factor = 20.0;
  c.kratio = 2.0;  // softer shear springs: a larger Timoshenko term
  check_chain(c);
}
