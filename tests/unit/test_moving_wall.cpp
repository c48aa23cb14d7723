// A moving rigid wall hitting a resting sphere (physics.md §3.4, §10.1).
//
// In the wall frame the sphere approaches at V and, with the linear no-tension spring and
// no damping, leaves at V (restitution 1): in the lab frame it leaves at 2V.  The leapfrog
// relative coordinate evolves exactly as for a fixed wall (the wall moves V dt per step in
// the same position stage), so the exit relative speed is within (w dt)^2/4 of V
// (see test_two_particle_impact.cpp, header), w = sqrt(kn / m).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;

// Regression test for the neighbour-list rebuild criterion: the wall starts farther than
// `skin` from the resting sphere, so the sphere is not in the ball-wall list at the first
// build and only a rebuild triggered by the wall's own travel (Wall::moved_since_build in
// Engine::step) can bring the contact in.  (In the engine version first reviewed for these
// tests the criterion used the particles' displacement only, and the wall passed through
// the sphere; fixed since.)
TEST_CASE("moving plane wall hits a resting sphere: sphere leaves at twice the wall speed", "[wall][moving]") {
  const double R = 1.0e-3, rho = 2650.0, kn = 1.0e6, V = 0.1;
  const double m = test::sphere_mass(R, rho);
  const double w = std::sqrt(kn / m);
  const double tc = std::numbers::pi / w;
  const double dt = tc / 50.0;
  const double wdt = w * dt;
  const double skin = 1.0e-4;
  const double gap = 1.5 * skin;  // outside the wall list at the first build

  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = kn;
  s.contact.ks = kn;
  s.contact.fric = 0.0;
  s.dt = dt;
  s.skin = skin;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  Engine e(Comm::world(), s);
  Wall piston;
  piston.name = "piston";
  piston.shape = PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3(0, 0, V)};
  e.walls().push_back(piston);
  e.particles().add_owned(0, Vec3(0, 0, R + gap), R, rho);
  e.initialize();

  // Run until the wall has covered the gap plus three contact durations.
  const long steps = static_cast<long>((gap / V + 3.0 * tc) / dt);
  double impulse_on_wall = 0.0;
  for (long k = 0; k < steps; ++k) {
    e.step();
    impulse_on_wall += e.walls()[0].force.z() * dt;
  }
  const auto& p = e.particles();
  // The sphere must not have been passed through: its centre is above the wall surface.
  const double wall_z = std::get<PlaneWall>(e.walls()[0].shape).point.z();
  CHECK(p.x[0].z() - wall_z > R);
  // Exit velocity 2V within (w dt)^2/4 * V (header).
  CHECK(std::abs(p.v[0].z() - 2.0 * V) <= 0.25 * wdt * wdt * V);
  // Momentum balance: the impulse the sphere gave the wall is -m * (change of its velocity).
  // (Exact up to round-off: v += F/m dt each step; ~7000 steps of 1e-16 -> 1e-9 is generous.)
  CHECK(impulse_on_wall == Approx(-m * p.v[0].z()).epsilon(1e-9));
}

TEST_CASE("shrinking cylinder wall hits a resting sphere: sphere leaves at twice the wall speed", "[wall][moving]") {
  // Along the radial line through the sphere the gap is rho - (Rc(t) - R) with Rc moving at
  // constant speed: the same 1-D problem as the plane (same tolerance).
  const double R = 1.0e-3, rho = 2650.0, kn = 1.0e6, V = 0.1, Rc = 5.0e-3;
  const double m = test::sphere_mass(R, rho);
  const double w = std::sqrt(kn / m);
  const double tc = std::numbers::pi / w;
  const double dt = tc / 50.0;
  const double wdt = w * dt;
  const double skin = 1.0e-4, gap = 1.5 * skin;
  const Vec3 er = Vec3(1.0, 2.0, 0.0).normalized();

  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = kn;
  s.contact.ks = kn;
  s.contact.fric = 0.0;
  s.dt = dt;
  s.skin = skin;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  Engine e(Comm::world(), s);
  Wall cyl;
  cyl.shape = CylinderWall{Vec3::Zero(), Vec3::UnitZ(), Rc, -V};
  e.walls().push_back(cyl);
  e.particles().add_owned(0, (Rc - R - gap) * er, R, rho);
  e.initialize();

  const long steps = static_cast<long>((gap / V + 3.0 * tc) / dt);
  Vec3 impulse_on_wall = Vec3::Zero();
  for (long k = 0; k < steps; ++k) {
    e.step();
    impulse_on_wall += e.walls()[0].force * dt;
  }
  const auto& p = e.particles();
  const double radius_now = std::get<CylinderWall>(e.walls()[0].shape).radius;
  // The radius accumulates -V dt over ~7000 steps: round-off ~ 7000 * 1e-16 relative.
  CHECK(radius_now == Approx(Rc - V * steps * dt).epsilon(1e-10));
  CHECK(radius_now - p.x[0].norm() > R);  // still inside, not passed through
  // Exit velocity -2V er within (w dt)^2/4 * V (header); no sideways component.
  CHECK((p.v[0] + 2.0 * V * er).norm() <= 0.25 * wdt * wdt * V);
  CHECK((impulse_on_wall + m * p.v[0]).norm() <= 1e-9 * m * V);  // round-off, as above
}
