// A sphere settling on rigid walls under gravity with PFC local damping (physics.md §4.1,
// §10.1, §11.1): the static overlap is m g / kn with the ball-facet deformability
// stiffness kn = pi R E*, and the wall reaction balances the weight.
//
// Tolerance 0.5 % on the overlap: local damping (alpha = 0.7) removes at least ~half of the
// oscillation amplitude per half cycle, and the runs below last > 200 oscillation periods,
// so the residual is far below round-off of the 1e-9 m overlap scale (the equilibrium is a
// fixed point of the damped scheme: F = 0 there, so the damping force vanishes too).  The
// 0.5 % band therefore only has to absorb round-off (1e-19 m positions vs 3e-9 m overlap)
// and still rejects a factor error in kn, a missing half of the force, or a wrong wall
// normal.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;

namespace {

constexpr double kPi = std::numbers::pi;

EngineSettings settle_settings(const Vec3& gravity) {
  EngineSettings s;
  s.contact.use_emod = true;
  s.contact.emod = 1.0e7;
  s.contact.kratio = 1.0;
  s.contact.fric = 0.5;  // ball-ball value; walls use Wall::fric
  s.motion.gravity = gravity;
  s.motion.local_damping = 0.7;
  s.dt = 0.0;  // automatic: 0.8 * critical timestep
  s.skin = 1.0e-4;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  return s;
}

}  // namespace

TEST_CASE("sphere resting on a plane wall: overlap m g / (pi R E*), reaction m g", "[wall][damping][emod]") {
  const double R = 1.0e-3, rho = 2650.0, g = 9.81, emod = 1.0e7;
  const double m = test::sphere_mass(R, rho);
  const double kn = kPi * R * emod;  // ball-facet: pi R^2 E* / R
  const double delta = m * g / kn;   // 3.5e-9 m

  Engine e(Comm::world(), settle_settings(Vec3(0, 0, -g)));
  Wall floor;
  floor.name = "floor";
  floor.shape = PlaneWall{Vec3(0, 0, -2.0e-3), Vec3::UnitZ(), Vec3::Zero()};
  floor.fric = 0.0;
  e.walls().push_back(floor);
  // Start just touching (zero overlap) and at rest: it sinks into the wall and oscillates.
  e.particles().add_owned(3, Vec3(1.0e-3, -2.0e-3, -2.0e-3 + R), R, rho);
  e.initialize();
  REQUIRE(e.wall_pairs().size() == 1);
  // Stiffness fixed at build by the deformability method (closed form: round-off only).
  CHECK(e.wall_pairs().kn[0] == Approx(kn).epsilon(1e-12));

  // Automatic dt = 0.8 sqrt(I / (ks R^2)) = 0.8 sqrt(0.4) sqrt(m/kn): w dt = 0.51, a period
  // is ~12 steps; 3000 steps are ~240 periods.
  e.run(3000);
  const auto& p = e.particles();
  const std::size_t i = test::index_of(p, 3);
  const double overlap = R - (p.x[i].z() - (-2.0e-3));
  CHECK(overlap == Approx(delta).epsilon(0.005));
  // At rest: the damped scheme converges to v = 0 (check on the scale of the initial
  // free-fall speed through the overlap, sqrt(2 g delta) ~ 2.6e-4 m/s, to 1e-3).
  CHECK(p.v[i].norm() <= 1e-3 * std::sqrt(2.0 * g * delta));
  // The normal passes through the centre: no torque, no spin, no lateral drift.
  CHECK(p.w[i].norm() == 0.0);
  CHECK(p.x[i].x() == 1.0e-3);
  CHECK(p.x[i].y() == -2.0e-3);

  // Reaction: the force the particle exerts on the wall is its weight, -m g z (0.5 %).
  const Wall& w = e.walls()[0];
  CHECK(w.force.z() == Approx(-m * g).epsilon(0.005));
  CHECK(std::abs(w.force.x()) + std::abs(w.force.y()) <= 1e-12 * m * g);
  CHECK(w.normal_force == Approx(m * g).epsilon(0.005));
  CHECK(w.contacts == 1);
  CHECK(w.stiffness_sum == Approx(kn).epsilon(1e-12));
}

TEST_CASE("sphere inside a cylinder wall pushed radially by gravity", "[wall][damping][emod]") {
  const double R = 1.0e-3, rho = 2650.0, g = 9.81, emod = 1.0e7, Rc = 4.0e-3;
  const double m = test::sphere_mass(R, rho);
  const double kn = kPi * R * emod;
  const double delta = m * g / kn;
  // Gravity in the cross-section plane, oblique to the coordinate axes; axis along z.
  const Vec3 ghat(0.6, -0.8, 0.0);

  Engine e(Comm::world(), settle_settings(g * ghat));
  Wall cyl;
  cyl.name = "cylinder";
  cyl.shape = CylinderWall{Vec3::Zero(), Vec3::UnitZ(), Rc, 0.0};
  cyl.fric = 0.0;
  e.walls().push_back(cyl);
  // Start touching the wall (centre at distance Rc - R from the axis) at rest.
  e.particles().add_owned(0, (Rc - R) * ghat + Vec3(0, 0, 1.0e-3), R, rho);
  e.initialize();
  REQUIRE(e.wall_pairs().size() == 1);
  CHECK(e.wall_pairs().kn[0] == Approx(kn).epsilon(1e-12));

  e.run(3000);
  const auto& p = e.particles();
  const std::size_t i = test::index_of(p, 0);
  const Vec3 radial(p.x[i].x(), p.x[i].y(), 0.0);
  // Equilibrium: the centre sits at Rc - R + m g / kn from the axis (0.5 %, file header).
  CHECK(radial.norm() - (Rc - R) == Approx(delta).epsilon(0.005));
  // ... along the gravity direction (no tangential force: frictionless, symmetric): the
  // off-line distance must be negligible against the overlap.
  CHECK(std::abs(radial.x() * ghat.y() - radial.y() * ghat.x()) <= 1e-3 * delta);
  CHECK(p.x[i].z() == 1.0e-3);

  // Reaction: the particle pushes the cylinder with its weight, m g ghat (0.5 %).
  const Wall& w = e.walls()[0];
  CHECK((w.force - m * g * ghat).norm() <= 0.005 * m * g);
  CHECK(w.normal_force == Approx(m * g).epsilon(0.005));
  CHECK(w.contacts == 1);
}
