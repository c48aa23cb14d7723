// Two bonded balls against the closed-form parallel-bond law (physics.md §5, §15.7 tests 1-2).
//
// Set-up shared by every case: ball gid 0 ("body 1") centred at x = -R1, ball gid 1
// ("body 2") at x = R2 - overlap0, so the contact normal is +x and the contact point sits at
// the origin. Both balls carry kFixedVelocity: the integrator leaves v and w alone, so the
// motion is prescribed exactly and p.f / p.t after a step hold that step's contact force and
// torque. Strength scatter rsd = 0, so every strength equals its mean exactly.
//
// Leapfrog facts used throughout: at step k the force is evaluated on positions after k
// position updates, and the bond has accumulated k increments of the prescribed relative
// motion, so the bond state after step k is the closed form at displacement k v dt (angle
// k w dt) up to round-off (~k ulp). A break is detected at the first step where the stress
// reaches the strength, so the stress at the break exceeds the strength by less than one
// step's increment; that increment is the tolerance of every break check below.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "core/timestep.hpp"
#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;
using rockdem::test::index_of;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 2650.0;

EngineSettings rig_settings(double dt) {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 2.0e6;
  s.contact.ks = 1.0e6;
  s.contact.fric = 10.0;  // no slip of the linear part in these tests
  s.motion.gravity = Vec3::Zero();
  s.motion.local_damping = 0.0;
  s.skin = 1.0e-4;
  s.dt = dt;
  s.domain.lo = Vec3::Constant(-0.01);
  s.domain.hi = Vec3::Constant(0.01);
  s.bond_law.mcf = 1.0;
  s.bond_law.tan_phi = std::tan(30.0 * kPi / 180.0);
  return s;
}

// Mean strengths, no scatter; every eligible pair bonded with lambda = `lambda`.
BondParams rig_bond(double emod, double kratio, double ten, double coh, double lambda = 1.0) {
  BondParams b;
  b.emod = emod;
  b.kratio = kratio;
  b.ten = ten;
  b.coh = coh;
  b.rsd = 0.0;
  b.mode = ThetaMode::kRadiusMultiplier;
  b.theta = lambda;
  b.fa_deg = 30.0;
  b.gap = 1e-12;  // touching balls: the computed gap is 0 to round-off
  return b;
}

struct Rig {
  std::unique_ptr<Engine> e;
  double r1 = 0, r2 = 0;

  ParticleStore& p() { return e->particles(); }
  std::size_t a() { return index_of(p(), 0); }
  std::size_t b() { return index_of(p(), 1); }
  // Prescribed kinematics of the two (velocity-fixed) balls.
  void move(const Vec3& va, const Vec3& wa, const Vec3& vb, const Vec3& wb) {
    p().v[a()] = va;
    p().w[a()] = wa;
    p().v[b()] = vb;
    p().w[b()] = wb;
  }
  const BondState& bond() const { return e->pairs().bonds.at(0); }
  bool bonded() const { return e->pairs().bond.at(0) >= 0; }
  double dist() { return (p().x[b()] - p().x[a()]).norm(); }
  Vec3 fb() { return p().f[b()]; }
  Vec3 fa() { return p().f[a()]; }
  Vec3 tb() { return p().t[b()]; }
  Vec3 ta() { return p().t[a()]; }
};

Rig make_rig(const EngineSettings& s, const BondParams& bp, double r1, double r2, double overlap0 = 0.0) {
  Rig rig;
  rig.r1 = r1;
  rig.r2 = r2;
  rig.e = std::make_unique<Engine>(Comm::world(), s);
  auto& p = rig.e->particles();
  p.flags[p.add_owned(0, Vec3(-r1, 0, 0), r1, kRho)] = kFixedVelocity;
  p.flags[p.add_owned(1, Vec3(r2 - overlap0, 0, 0), r2, kRho)] = kFixedVelocity;
  rig.e->initialize();  // builds the pair list: bonds can be installed right away
  REQUIRE(rig.e->pairs().size() == 1);
  // The bond law (beta, phi_b) travels with the bond parameters (install_bonds sets it).
  // Most tests here choose it in the engine settings (rig_settings), so copy it over; a
  // test that leaves the settings at the engine defaults (tan phi = 0) uses bp's own.
  BondParams with_law = bp;
  if (s.bond_law.tan_phi > 0.0) {
    with_law.mcf = s.bond_law.mcf;
    with_law.fa_deg = std::atan(s.bond_law.tan_phi) * 180.0 / kPi;
  }
  REQUIRE(rig.e->install_bonds(with_law) == 1);
  return rig;
}

// Step until a bond breaks (or max_steps); returns the steps taken and the break record.
struct BreakResult {
  long steps = -1;
  BondBreak brk;
};
BreakResult step_until_break(Rig& rig, long max_steps) {
  for (long k = 1; k <= max_steps; ++k) {
    rig.e->step();
    auto br = rig.e->take_breaks();
    if (!br.empty()) {
      REQUIRE(br.size() == 1);
      return {k, br[0]};
    }
  }
  return {};
}

// Pure bending by counter-rotating the balls about z (an axis in the contact plane) at +-w:
// the contact-point velocities are w z x (-R x) and -w z x (R x), both -R w y, so there is no
// shear, only the relative rotation 2 w dt per step. Returns the steps to the break.
long bending_break_steps(const EngineSettings& s, const BondParams& bp, double w) {
  Rig rig = make_rig(s, bp, 1e-3, 1e-3);
  rig.move(Vec3::Zero(), Vec3(0, 0, -w), Vec3::Zero(), Vec3(0, 0, w));
  const BreakResult r = step_until_break(rig, 100000);
  REQUIRE(r.steps > 0);
  CHECK(r.brk.mode == BondStatus::kTension);
  CHECK(r.brk.fn == 0.0);  // no normal force in pure bending
  CHECK(r.brk.fs == 0.0);
  return r.steps;
}

}  // namespace

TEST_CASE("bonded pair in axial extension: Fn = -kn_b A (d - d0), kn_b = E_b/(R1+R2), A = pi (lambda min R)^2",
          "[bond][pbond]") {
  const double r1 = 1.0e-3, r2 = 0.6e-3, lambda = 0.8, Eb = 1.0e9, dt = 1e-7, v = 1e-3;
  EngineSettings s = rig_settings(dt);
  // Unbreakable here: the strengths are far above the stresses reached.
  Rig rig = make_rig(s, rig_bond(Eb, 1.0, 1e12, 1e12, lambda), r1, r2);
  const double knb = Eb / (r1 + r2);
  const double Rb = lambda * std::min(r1, r2);
  const double A = kPi * Rb * Rb;
  // The stored per-bond geometry and stiffness are closed-form products: a few ulp.
  CHECK(rig.bond().radius == Approx(Rb).epsilon(1e-14));
  CHECK(rig.bond().kn == Approx(knb).epsilon(1e-14));
  CHECK(rig.bond().ks == Approx(knb).epsilon(1e-14));
  CHECK(rig.bond().ten == 1e12);  // rsd = 0: exactly the mean
  const double d0 = r1 + r2;
  rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero());
  for (int k = 1; k <= 300; ++k) {
    rig.e->step();
    if (k % 50 != 0) continue;
    const double ext = rig.dist() - d0;
    REQUIRE(ext > 0.0);
    const double expect = -knb * A * ext;  // force on ball 1 along +x (tension pulls it back)
    // Tolerance 1e-9: the extension (~1e-8 m) is a difference of ~1e-3 m coordinates
    // (relative round-off ~1e-19/1e-8 = 1e-11) and the bond sums k ~ 300 increments (~1e-13).
    CHECK(rig.fb().x() == Approx(expect).epsilon(1e-9));
    CHECK(rig.bond().fn == Approx(expect).epsilon(1e-9));
    // Newton's third law is exact (+fc / -fc) and the line of action is the x axis.
    CHECK(rig.fa().x() == -rig.fb().x());
    CHECK(std::hypot(rig.fb().y(), rig.fb().z()) <= 1e-12 * std::abs(expect));
    CHECK(rig.tb().norm() <= 1e-12 * std::abs(expect) * r2);
    CHECK(rig.ta().norm() <= 1e-12 * std::abs(expect) * r1);
    // The unbonded linear part carries nothing in tension.
    CHECK(rig.e->pairs().state[0].fn == 0.0);
  }
}

TEST_CASE("bond breaks in tension when -Fn/A reaches sigma_c, and carries nothing afterwards", "[bond][pbond][break]") {
  const double r = 1.0e-3, Eb = 1.0e9, dt = 1e-7, v = 0.0213, ten = 1.0e6, coh = 1.0e7;
  EngineSettings s = rig_settings(dt);
  Rig rig = make_rig(s, rig_bond(Eb, 1.0, ten, coh), r, r);
  const double knb = Eb / (2 * r), A = kPi * r * r;
  const double dsig = knb * v * dt;  // normal-stress increment per step (~1.1e-3 sigma_c)
  // Shear strength at the break is c - sigma_c tan(phi) > 0, so tension governs.
  REQUIRE(coh - ten * s.bond_law.tan_phi > 0.0);
  rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero());
  const BreakResult r1 = step_until_break(rig, 100000);
  REQUIRE(r1.steps > 0);
  CHECK(r1.brk.mode == BondStatus::kTension);
  CHECK(r1.brk.a == 0);
  CHECK(r1.brk.b == 1);
  CHECK(r1.brk.radius == Approx(r).epsilon(1e-14));
  CHECK(r1.brk.time == Approx(r1.steps * dt).epsilon(1e-12));
  CHECK(r1.brk.normal.x() == Approx(1.0).epsilon(1e-15));
  // Stress at the break: in [sigma_c, sigma_c + one increment) (1e-9 relative slack for
  // round-off in the accumulated force).
  const double sig_break = -r1.brk.fn / A;
  CHECK(sig_break >= ten * (1 - 1e-9));
  CHECK(sig_break < ten + dsig * (1 + 1e-6));
  // The same from the prescribed kinematics: the break step is the first k with k dsig >= sigma_c.
  CHECK(r1.steps == static_cast<long>(std::ceil(ten / dsig)));
  // The step that breaks already applies no bond force (PFC removes it instantly).
  CHECK(rig.fb().norm() == 0.0);
  CHECK(rig.fa().norm() == 0.0);
  CHECK_FALSE(rig.bonded());
  CHECK(rig.bond().status == BondStatus::kTension);
  {
    const GlobalStats g = rig.e->stats();
    CHECK(g.bonds == 0);
    CHECK(g.broken_tension == 1);
    CHECK(g.broken_shear == 0);
  }
  // Separating further: no force at all (no tension in the linear part, no bond).
  for (int k = 0; k < 20; ++k) {
    rig.e->step();
    CHECK(rig.fb().norm() == 0.0);
  }
  // Push back into overlap: now a plain linear contact, F = kn * overlap, no bond term.
  rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(-v, 0, 0), Vec3::Zero());
  double max_overlap = 0.0;
  for (int k = 0; k < 2 * static_cast<int>(r1.steps) + 60; ++k) {
    rig.e->step();
    const double ov = 2 * r - rig.dist();
    if (ov > 0) {
      max_overlap = std::max(max_overlap, ov);
      CHECK(rig.fb().x() == Approx(s.contact.kn * ov).epsilon(1e-9));
    } else {
      CHECK(rig.fb().norm() == 0.0);
    }
  }
  CHECK(max_overlap > 1e-6);  // the check above really saw compression
  CHECK(rig.e->take_breaks().empty());
}

TEST_CASE(
    "pure bending: Mb = kn_b I theta; tensile break at beta kn_b theta Rb = sigma_c; beta = 0.5 doubles the angle",
    "[bond][pbond][break]") {
  const double r = 1.0e-3, Eb = 1.0e9, dt = 1e-7, ten = 1.0e6, coh = 1.0e7, w = 5.13;
  const double knb = Eb / (2 * r), I = 0.25 * kPi * r * r * r * r;
  const double dth = 2 * w * dt;  // relative rotation per step
  EngineSettings s = rig_settings(dt);
  const BondParams bp = rig_bond(Eb, 1.0, ten, coh);

  SECTION("moment follows kn_b I theta") {
    Rig rig = make_rig(s, bp, r, r);
    rig.move(Vec3::Zero(), Vec3(0, 0, -w), Vec3::Zero(), Vec3(0, 0, w));
    for (int k = 1; k <= 1000; ++k) {
      rig.e->step();
      if (k % 100 != 0) continue;
      const double theta = k * dth;
      // Bending moment on body 2 opposes the relative rotation: -kn_b I theta z. Tolerance:
      // k identical increments summed, ~k ulp.
      CHECK(rig.tb().z() == Approx(-knb * I * theta).epsilon(1e-11));
      CHECK(rig.ta().z() == Approx(knb * I * theta).epsilon(1e-11));
      CHECK(std::hypot(rig.tb().x(), rig.tb().y()) <= 1e-12 * knb * I * theta);
      CHECK(rig.fb().norm() == 0.0);  // no force: no normal or shear motion at the contact
      // Peripheral stress sigma = beta |Mb| Rb / I = kn_b theta Rb (beta = 1).
      const BondStresses st = bond_stresses(rig.bond(), s.bond_law.mcf, s.bond_law.tan_phi);
      CHECK(st.sigma == Approx(knb * theta * r).epsilon(1e-11));
      CHECK(st.tau == 0.0);
    }
  }

  SECTION("break angle sigma_c / (beta kn_b Rb), doubled by beta = 0.5") {
    const long k1 = bending_break_steps(s, bp, w);
    const double th1 = ten / (knb * r);  // beta = 1: 2e-3 rad
    // The break is the first step with theta >= theta*: theta_{k-1} < theta* <= theta_k.
    CHECK(k1 * dth >= th1 * (1 - 1e-9));
    CHECK((k1 - 1) * dth < th1);
    EngineSettings s2 = s;
    s2.bond_law.mcf = 0.5;
    const long k2 = bending_break_steps(s2, bp, w);
    const double th2 = ten / (0.5 * knb * r);
    CHECK(k2 * dth >= th2 * (1 - 1e-9));
    CHECK((k2 - 1) * dth < th2);
    // Ratio of break angles 2 within the two discretisation errors (one step each).
    CHECK(std::abs(static_cast<double>(k2) / k1 - 2.0) <= 2.0 / k1);
  }
}

TEST_CASE("twisting: Mt = ks_b J theta; shear break at beta ks_b theta Rb = c (no normal stress)",
          "[bond][pbond][break]") {
  const double r = 1.0e-3, Eb = 1.0e9, kratio = 2.0, dt = 1e-7, ten = 1.0e7, coh = 1.0e6, w = 20.5;
  const double knb = Eb / (2 * r), ksb = knb / kratio, J = 0.5 * kPi * r * r * r * r;
  const double dth = w * dt;
  EngineSettings s = rig_settings(dt);
  for (double beta : {1.0, 0.5}) {
    CAPTURE(beta);
    s.bond_law.mcf = beta;
    Rig rig = make_rig(s, rig_bond(Eb, kratio, ten, coh), r, r);
    // Spin about the normal: w x (-R x) = 0, so no shear at the contact point, only twist.
    rig.move(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(w, 0, 0));
    long k = 0;
    bool broke = false;
    BondBreak brk;
    while (k < 100000) {
      rig.e->step();
      ++k;
      auto br = rig.e->take_breaks();
      if (!br.empty()) {
        broke = true;
        brk = br[0];
        break;
      }
      if (k % 500 == 0) {
        // Twisting moment on body 2: -ks_b J theta x (uses ks_b: kratio = 2 tells kn from ks).
        CHECK(rig.tb().x() == Approx(-ksb * J * k * dth).epsilon(1e-11));
        CHECK(rig.ta().x() == Approx(ksb * J * k * dth).epsilon(1e-11));
        CHECK(rig.fb().norm() == 0.0);
      }
    }
    REQUIRE(broke);
    CHECK(brk.mode == BondStatus::kShear);
    // tau = beta |Mt| Rb / J = beta ks_b theta Rb reaches c (sigma_n = 0 so tau_c = c).
    const double th_star = coh / (beta * ksb * r);
    CHECK(k * dth >= th_star * (1 - 1e-9));
    CHECK((k - 1) * dth < th_star);
  }
}

TEST_CASE("shear break under normal stress: |Fs|/A = c - sigma_n tan(phi_b) (Mohr-Coulomb, tension positive)",
          "[bond][pbond][break]") {
  // Stiff bond (E_b = 1e10) so that the shear displacement at failure is tiny (y*/d ~ 2e-4)
  // and the normal stays essentially fixed. The pair is first loaded normally to sigma_n
  // (compression: sigma_n = -s), then sheared along y at constant speed until it breaks.
  //
  // Geometry: shearing by y turns the line of centres, lengthening it by y^2/(2d); the
  // normal stress then changes by kn_b y^2 / (2 d), and the strength by tan(phi) times that.
  // That bound (computed below, x2) is the slack on top of one step's shear increment.
  const double r = 1.0e-3, Eb = 1.0e10, dt = 1e-7, ten = 2.0e6, coh = 1.0e6;
  const double knb = Eb / (2 * r), ksb = knb, A = kPi * r * r, d = 2 * r;
  EngineSettings s = rig_settings(dt);
  const double tphi = s.bond_law.tan_phi;
  const BondParams bp = rig_bond(Eb, 1.0, ten, coh);

  struct Outcome {
    double sn, tau, tau_pred, dtau, slack;
  };
  auto run = [&](double sn_target) {
    // sn_target: normal stress, tension positive. Reach it in 400 steps of normal motion.
    const double disp = sn_target / knb;  // > 0 opens the pair
    const int n_load = 400;
    Rig rig = make_rig(s, bp, r, r);
    rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(disp / (n_load * dt), 0, 0), Vec3::Zero());
    for (int k = 0; k < n_load; ++k) rig.e->step();
    REQUIRE(rig.bonded());
    CHECK(-rig.bond().fn / A == Approx(sn_target).epsilon(1e-9));
    REQUIRE(rig.e->take_breaks().empty());
    const double tau_pred = coh - std::min(sn_target, ten) * tphi;
    const double ystar = tau_pred / ksb;
    const double vs = ystar / (5000.0 * dt);  // ~5000 steps to failure
    rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(0, vs, 0), Vec3::Zero());
    const BreakResult br = step_until_break(rig, 20000);
    REQUIRE(br.steps > 0);
    CHECK(br.brk.mode == BondStatus::kShear);
    Outcome o;
    o.sn = -br.brk.fn / A;
    o.tau = br.brk.fs / A;
    o.tau_pred = tau_pred;
    o.dtau = ksb * vs * dt;
    o.slack = 2.0 * tphi * knb * ystar * ystar / (2 * d);
    // The normal stress barely moved during the shear (same bound).
    CHECK(std::abs(o.sn - sn_target) <= o.slack / tphi + 1e-9 * std::abs(sn_target));
    // Break within [tau_c, tau_c + one increment] up to the geometric slack.
    CHECK(o.tau >= o.tau_pred - o.slack);
    CHECK(o.tau <= o.tau_pred + o.dtau + o.slack);
    return o;
  };

  const Outcome c1 = run(-2.0e6);  // 2 MPa compression: tau_c = c + 2 MPa tan(phi)
  const Outcome c2 = run(-5.0e6);  // 5 MPa compression
  const Outcome t1 = run(+1.0e6);  // tension below sigma_c: tau_c = c - 1 MPa tan(phi) (weaker)
  // Compression strengthens, tension weakens.
  CHECK(c2.tau > c1.tau);
  CHECK(t1.tau < coh);
  // Slope of the failure envelope: d tau / d(-sigma_n) = tan(phi), to the summed step and
  // geometric errors of the two runs.
  const double slope = (c2.tau - c1.tau) / (c1.sn - c2.sn);
  const double tol = (c1.dtau + c2.dtau + c1.slack + c2.slack) / (c1.sn - c2.sn);
  CHECK(std::abs(slope - tphi) <= tol);
  // Intercept: c.
  const double c_fit = c1.tau + c1.sn * slope;
  CHECK(std::abs(c_fit - coh) <= c1.dtau + c1.slack + std::abs(c1.sn) * tol);
}

TEST_CASE("bond_check decides as bond_stresses compared with the strengths", "[bond][pbond][break]") {
  // The step's break test (squared, multiplied through by A R) against the textbook form:
  // sigma >= sigma_c -> tension, else tau >= tau_c -> shear. Random states over both signs of
  // Fn, moments and shear forces around the strengths, beta 0 / 0.5 / 1, strength factor
  // 0 / 0.6 / 1. Only states within 1e-9 of a threshold (where round-off may decide either
  // way) are skipped; the rest must agree exactly, and every outcome must occur.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long agree = 0, ties = 0, n_tension = 0, n_shear = 0, n_intact = 0;
  for (int k = 0; k < 30000; ++k) {
    BondState b;
    b.radius = 1e-4 * (1.0 + std::abs(u(rng)) * 9.0);
    b.ten = 1e7 * (1.0 + std::abs(u(rng)));
    b.coh = 2e7 * (1.0 + std::abs(u(rng)));
    const double A = b.area(), R = b.radius;
    const double beta = (k % 3) * 0.5, strength = (k / 3) % 3 == 0 ? 0.0 : ((k / 3) % 3 == 1 ? 0.6 : 1.0);
    const double tphi = std::tan((30.0 + 45.0 * std::abs(u(rng))) * std::numbers::pi / 180.0);
    b.fn = 2.0 * u(rng) * b.ten * A;                       // -2..2 sigma_c A
    b.fs = Vec3(u(rng), u(rng), 0.0) * (0.6 * b.coh * A);  // |tau| ~ 0.5 c
    b.mb = Vec3(u(rng), 0.0, u(rng)) * (0.3 * b.ten * A * R / std::max(beta, 0.5));
    b.mt = u(rng) * 0.3 * b.coh * A * R / std::max(beta, 0.5);
    const BondStresses st = bond_stresses(b, beta, tphi, strength);
    const double ten = strength * b.ten;
    const double scale = std::max({std::abs(st.sigma), std::abs(ten), std::abs(st.tau), std::abs(st.tau_c), 1.0});
    if (std::abs(st.sigma - ten) < 1e-9 * scale || std::abs(st.tau - st.tau_c) < 1e-9 * scale) {
      ++ties;
      continue;
    }
    const BondStatus want = st.sigma >= ten      ? BondStatus::kTension
                            : st.tau >= st.tau_c ? BondStatus::kShear
                                                 : BondStatus::kIntact;
    const BondStatus got = bond_check(b, beta, tphi, strength);
    agree += got == want;
    if (got != want)
      FAIL_CHECK("state " << k << ": sigma " << st.sigma << " vs " << ten << ", tau " << st.tau << " vs " << st.tau_c);
    n_tension += want == BondStatus::kTension;
    n_shear += want == BondStatus::kShear;
    n_intact += want == BondStatus::kIntact;
  }
  CHECK(ties < 10);
  CHECK(agree + ties == 30000);
  CHECK(n_tension > 1000);
  CHECK(n_shear > 1000);
  CHECK(n_intact > 1000);
}

TEST_CASE("bond shear strength is capped at c - sigma_c tan(phi) when sigma_n exceeds sigma_c", "[bond][pbond]") {
  // bond_stresses() directly (the cap can never decide a break inside update_bond: sigma_n >
  // sigma_c implies sigma >= sigma_n > sigma_c, which breaks in tension first).
  BondState b;
  b.radius = 1e-3;
  b.ten = 1e6;
  b.coh = 5e6;
  const double A = b.area(), I = b.inertia(), tphi = 0.4, beta = 0.7;
  b.fn = -1.5 * b.ten * A;  // sigma_n = 1.5 sigma_c
  CHECK(bond_stresses(b, beta, tphi).tau_c == Approx(b.coh - b.ten * tphi).epsilon(1e-14));
  b.fn = -0.5 * b.ten * A;  // sigma_n = 0.5 sigma_c: no cap
  CHECK(bond_stresses(b, beta, tphi).tau_c == Approx(b.coh - 0.5 * b.ten * tphi).epsilon(1e-14));
  b.fn = 3.0 * b.ten * A;  // compression
  CHECK(bond_stresses(b, beta, tphi).tau_c == Approx(b.coh + 3.0 * b.ten * tphi).epsilon(1e-14));
  // sigma and tau with moments: sigma = -Fn/A + beta |Mb| R/I, tau = |Fs|/A + beta |Mt| R/J.
  b.mb = Vec3(0, 3e-4, 4e-4);  // |Mb| = 5e-4
  b.mt = -2e-4;                // the sign does not matter
  b.fs = Vec3(0, 6.0, 8.0);    // |Fs| = 10
  const BondStresses st = bond_stresses(b, beta, tphi);
  CHECK(st.sigma == Approx(-3.0 * b.ten + beta * 5e-4 * b.radius / I).epsilon(1e-13));
  CHECK(st.tau == Approx(10.0 / A + beta * 2e-4 * b.radius / (2 * I)).epsilon(1e-13));
}

TEST_CASE("study strengths (c = 2 sigma_c, phi = 75 deg): pure tension fails in shear at sigma_n = c / tan(phi)",
          "[bond][pbond][break]") {
  // With c - sigma_n tan(phi) reaching 0 before sigma_n reaches sigma_c, the shear check
  // (tau = 0 >= tau_c) fires at sigma_n = c / tan(phi) = 0.536 sigma_c: with the Table 2
  // strengths a bond in pure tension breaks in "shear" at about half its tensile strength.
  // This is what the §5.5 law says; the test pins it so a change of the law is noticed.
  const double r = 1.0e-3, Eb = 1.0e9, dt = 1e-7, v = 0.0213, ten = 8.32e6, coh = 16.64e6;
  EngineSettings s = rig_settings(dt);
  s.bond_law.tan_phi = std::tan(75.0 * kPi / 180.0);
  Rig rig = make_rig(s, rig_bond(Eb, 1.0, ten, coh), r, r);
  const double knb = Eb / (2 * r), A = kPi * r * r, dsig = knb * v * dt;
  rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero());
  const BreakResult br = step_until_break(rig, 100000);
  REQUIRE(br.steps > 0);
  CHECK(br.brk.mode == BondStatus::kShear);
  const double sn = -br.brk.fn / A, sn_star = coh / s.bond_law.tan_phi;
  CHECK(sn_star < ten);
  CHECK(sn >= sn_star * (1 - 1e-9));
  CHECK(sn < sn_star + dsig * (1 + 1e-6));
}

TEST_CASE("the linear contact acts in parallel with the bond; bond forces start at zero where installed",
          "[bond][pbond][contact]") {
  const double r = 1.0e-3, Eb = 1.0e9, dt = 1e-7, v = 0.01;
  const double knb = Eb / (2 * r), A = kPi * r * r;
  EngineSettings s = rig_settings(dt);
  const double kn = s.contact.kn, ks = s.contact.ks;
  const BondParams bp = rig_bond(Eb, 1.0, 1e12, 1e12);
  // Round-off tolerance 1e-9: overlaps (~1e-7 m) are differences of ~1e-3 m coordinates.

  SECTION("installed at zero overlap: compression gives (kn + kn_b A) overlap; shear (ks + ks_b A) u_s") {
    Rig rig = make_rig(s, bp, r, r);
    rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(-v, 0, 0), Vec3::Zero());
    for (int k = 1; k <= 100; ++k) rig.e->step();
    const double ov = 2 * r - rig.dist();
    REQUIRE(ov > 0.0);
    CHECK(rig.fb().x() == Approx((kn + knb * A) * ov).epsilon(1e-9));
    CHECK(rig.e->pairs().state[0].fn == Approx(kn * ov).epsilon(1e-9));
    CHECK(rig.bond().fn == Approx(knb * A * ov).epsilon(1e-9));
    // Now shear along y by u_s = 100 v dt = 1e-7 m (friction 10: no slip). The normal turns
    // by u_s/d = 5e-5 rad, so compare the force component normal to the current line of
    // centres with (ks + ks_b A) u_s; the tangential displacement is u_s cos(angle) = u_s to
    // ~1e-9, and the stored forces keep their length when re-projected.
    rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(0, v, 0), Vec3::Zero());
    for (int k = 1; k <= 100; ++k) rig.e->step();
    const Vec3 n = (rig.p().x[rig.b()] - rig.p().x[rig.a()]).normalized();
    const Vec3 f = rig.fb();
    const Vec3 ft = f - f.dot(n) * n;
    const double us = 100 * v * dt;
    CHECK(ft.norm() == Approx((ks + knb * A) * us).epsilon(1e-6));
    CHECK(ft.normalized().dot(Vec3::UnitY()) == Approx(-1.0).epsilon(1e-6));  // resists the motion
  }

  SECTION("installed at overlap delta0: the locked-in linear force stays, the bond starts at zero") {
    const double delta0 = 2e-7;
    Rig rig = make_rig(s, bp, r, r, delta0);
    rig.move(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
    rig.e->step();
    CHECK(rig.fb().x() == Approx(kn * delta0).epsilon(1e-9));
    CHECK(rig.bond().fn == 0.0);
    // Open by Delta: F = kn (delta0 - Delta)+ - kn_b A Delta.
    rig.move(Vec3::Zero(), Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero());
    for (int k = 1; k <= 300; ++k) {
      rig.e->step();
      const double Delta = rig.dist() - (2 * r - delta0);
      const double expect = kn * std::max(0.0, delta0 - Delta) - knb * A * Delta;
      CHECK(rig.fb().x() == Approx(expect).epsilon(1e-9).margin(1e-9 * knb * A * delta0));
    }
    CHECK(rig.dist() > 2 * r);  // both regimes visited (Delta up to 1.5 delta0)
  }
}

TEST_CASE("the automatic timestep accounts for bonds installed after initialize", "[bond][timestep]") {
  // Regression for a fixed bug (Engine::install_bonds now recomputes dt; before, dt_ was only recomputed in
  // rebuild(), so after install_bonds() the engine keeps stepping with the timestep of the
  // unbonded contacts until the next neighbour rebuild (possibly never, for a bonded solid
  // at rest). Here the bond doubles the translational and multiplies the rotational
  // stiffness, so dt stays 1.8x above dt_safety * dt_crit. Fix: recompute dt_ at the end
  // of install_bonds (factor the dt block of rebuild() into a function) when s_.dt == 0.
  EngineSettings s = rig_settings(0.0);  // automatic timestep
  auto e = std::make_unique<Engine>(Comm::world(), s);
  auto& p = e->particles();
  p.add_owned(0, Vec3(-1e-3, 0, 0), 1e-3, kRho);
  p.add_owned(1, Vec3(1e-3, 0, 0), 1e-3, kRho);
  e->initialize();
  const double dt_before = e->dt();
  REQUIRE(e->install_bonds(rig_bond(1e9, 1.0, 1e12, 1e12)) == 1);
  const double crit = critical_timestep(e->particles(), e->pairs(), e->wall_pairs());
  REQUIRE(crit < dt_before / s.dt_safety);  // the bond really lowers the limit
  e->step();
  CHECK(e->dt() <= s.dt_safety * crit * (1 + 1e-12));
}

TEST_CASE("BondParams moment factor and friction angle reach the bond law", "[bond][pbond]") {
  // Regression: Engine::install_bonds sets the bond law (beta, tan phi_b) from the BondParams,
  // so ThetaMode::kMomentFactor (beta = theta_b) and BondParams::fa_deg take effect.
  const double r = 1.0e-3, Eb = 1.0e9, dt = 1e-7, ten = 1.0e6, coh = 1.0e7, w = 5.13;
  const double knb = Eb / (2 * r);
  EngineSettings s = rig_settings(dt);
  s.bond_law = BondLaw{};  // engine defaults: what a user gets who only fills BondParams
  BondParams bp = rig_bond(Eb, 1.0, ten, coh);
  bp.mode = ThetaMode::kMomentFactor;
  bp.theta = 0.5;
  bp.rmul = 1.0;
  // Behaviour: the bending break angle must be that of beta = theta = 0.5.
  const long k = bending_break_steps(s, bp, w);
  const double th_star = ten / (0.5 * knb * r);
  CHECK(k * 2 * w * dt >= th_star * (1 - 1e-9));
  CHECK((k - 1) * 2 * w * dt < th_star);
  // And the friction angle of the params (30 deg) must be the one the engine applies.
  Rig rig = make_rig(s, bp, r, r);
  CHECK(rig.e->settings().bond_law.tan_phi == Approx(bp.tan_phi()).epsilon(1e-12));
  CHECK(rig.e->settings().bond_law.mcf == Approx(0.5).epsilon(1e-12));
}

TEST_CASE("a rigidly rotating bonded pair carries no bond force", "[bond][pbond]") {
  // The normal increment must be the change of the centre distance (its second-order
  // expansion, core/contact_forces.cpp), not dd . n with n the end-of-step normal. The pair is turned rigidly about z by alpha = W dt per step
  // (prescribed centre steps are exact chords of the rotation, both balls spin at W), so the
  // centre distance stays 2R to round-off and nothing deforms. The relative displacement of
  // a step, the chord d [(1 - cos alpha) n_new + sin alpha t], is projected on n_new and
  // registered as an opening d alpha^2 / 2: after k steps the bond carries a spurious tension
  // kn_b A k d alpha^2 / 2 (here 3.1e-3 N, 1e-3 of sigma_c A for sigma_c = 1 MPa; it grows
  // with the rotation angle times W dt). The same ratchet pumps energy into a self-stressed
  // lattice (test_bond_energy.cpp). Fix: take the normal part with the mid-step normal
  // normalize(n_old + n_new), for which the chord's projection is zero, or carry Fn in total
  // form -kn_b A (d - d_install).
  const double r = 1.0e-3, Eb = 1.0e9, dt = 1e-7, W = 100.0;
  const double knb = Eb / (2 * r), A = kPi * r * r, alpha = W * dt;
  EngineSettings s = rig_settings(dt);
  Rig rig = make_rig(s, rig_bond(Eb, 1.0, 1e12, 1e12), r, r);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(alpha, Vec3::UnitZ()).toRotationMatrix();
  const long n_steps = 20000;  // 0.2 rad
  for (long k = 0; k < n_steps; ++k) {
    // Rigid motion about the origin (the contact point): chord velocities, spin W.
    const Vec3 xa = rig.p().x[rig.a()], xb = rig.p().x[rig.b()];
    rig.move((rot * xa - xa) / dt, Vec3(0, 0, W), (rot * xb - xb) / dt, Vec3(0, 0, W));
    rig.e->step();
  }
  REQUIRE(rig.bonded());
  CHECK(std::abs(rig.dist() - 2 * r) <= 1e-14);  // premise: nothing stretched
  const double spurious = knb * A * n_steps * 2 * r * alpha * alpha / 2;
  INFO("bond fn " << rig.bond().fn << " N; ratchet prediction " << -spurious << " N");
  // Round-off: 1e-14 m of stretch.
  CHECK(std::abs(rig.bond().fn) <= knb * A * 1e-14);
  CHECK(rig.bond().fs.norm() <= knb * A * 1e-14);
}
