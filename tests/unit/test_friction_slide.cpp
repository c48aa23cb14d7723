// A sphere launched without spin on a horizontal frictional plane (physics.md §4.3, §3.6):
// the classic slip-then-roll problem of a solid sphere.
//
//   slip phase:  dv/dt = -mu g,  dw/dt = mu m g R / I = 2.5 mu g / R
//   rolling when v = w R, at t_roll = v0 / (3.5 mu g), with v_f = 5/7 v0
//   (angular momentum about the contact point, m v R + I w, is conserved).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;

namespace {

// Least-squares slope of y(t).
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
    stt += t[k] * t[k];
    sty += t[k] * y[k];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

}  // namespace

TEST_CASE("sphere sliding on a frictional plane: deceleration mu g, then rolls at 5/7 v0", "[friction][wall]") {
  const double R = 1.0e-3, rho = 2650.0, g = 9.81, mu = 0.3, v0 = 0.1;
  const double kn = 1.0e4, ks = 1.0e4;
  const double m = test::sphere_mass(R, rho);
  // Resting overlap m g / kn = 1.1e-8 m = 1e-5 R: the contact arm equals R to 1e-5.
  const double delta_eq = m * g / kn;
  const double t_roll = v0 / (3.5 * mu * g);
  // dt = 1/20 of sqrt(m/kn) (the shear/rotation coupling mode has sqrt(m/(3.5 ks)), still
  // > 10 dt): ~6000 steps to the onset of rolling.
  const double dt = 0.05 * std::sqrt(m / kn);

  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = kn;
  s.contact.ks = ks;
  // The sphere starts at the exact equilibrium overlap with zero vertical velocity, so the
  // normal force is m g from the first step.  The normal dashpot (beta_n = 0.3) only damps
  // residual vertical motion (round-off); it acts along the normal, so it cannot change the
  // horizontal deceleration.  No local damping: Cundall damping would also act on the
  // decelerating horizontal motion and change its rate by (1 + alpha).
  s.contact.beta_n = 0.3;
  s.contact.beta_s = 0.0;
  s.motion.gravity = Vec3(0, 0, -g);
  s.motion.local_damping = 0.0;
  s.dt = dt;
  s.skin = 1.0e-4;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  Engine e(Comm::world(), s);
  Wall floor;
  floor.name = "floor";
  floor.shape = PlaneWall{};  // z = 0, normal +z
  floor.fric = mu;
  e.walls().push_back(floor);
  auto& p = e.particles();
  const std::size_t i0 = p.add_owned(7, Vec3(-0.004, 0, R - delta_eq), R, rho);
  p.v[i0] = Vec3(v0, 0, 0);
  e.initialize();
  REQUIRE(e.wall_pairs().size() == 1);

  // Record the slip phase between 10 % and 90 % of t_roll (away from the transition).
  std::vector<double> ts, vx, wy;
  double wall_fx_sum = 0.0, wall_fz_sum = 0.0;
  long wall_samples = 0;
  const long n_total = static_cast<long>(3.0 * t_roll / dt);
  for (long k = 0; k < n_total; ++k) {
    e.step();
    const double t = e.time();
    if (t > 0.1 * t_roll && t < 0.9 * t_roll) {
      const auto& q = e.particles();
      const std::size_t i = test::index_of(q, 7);
      ts.push_back(t);
      vx.push_back(q.v[i].x());
      wy.push_back(q.w[i].y());
      wall_fx_sum += e.walls()[0].force.x();
      wall_fz_sum += e.walls()[0].force.z();
      ++wall_samples;
    }
  }
  REQUIRE(ts.size() > 1000);
  // The list was rebuilt many times (the sphere travels ~0.4 mm, skin/2 = 50 um), so the
  // shear history also survived rebuilds and particle re-sorting.
  CHECK(e.counters().rebuilds > 5);

  // Slip phase.  In exact arithmetic every step changes v by -mu F_n/m dt with F_n = m g, so
  // the fitted slope is exact up to the residual normal oscillation (none: started at
  // equilibrium).  Tolerance 1 % (requested accuracy).
  CHECK(slope(ts, vx) == Approx(-mu * g).epsilon(0.01));
  // Spin-up dw/dt = mu m g R / I = 2.5 mu g / R; the arm is R - delta_eq (1e-5 R): 1 %.
  CHECK(slope(ts, wy) == Approx(2.5 * mu * g / R).epsilon(0.01));
  // The floor carries the sphere's weight and the friction force (force ON the wall is
  // +mu m g along the motion and -m g vertically): 1 %.
  CHECK(wall_fx_sum / wall_samples == Approx(mu * m * g).epsilon(0.01));
  CHECK(wall_fz_sum / wall_samples == Approx(-m * g).epsilon(0.01));

  // After 3 t_roll the sphere rolls: v = 5/7 v0 and w = v / R.  Once sticking, the shear
  // spring and the sphere's inertia form an undamped oscillator of frequency
  // sqrt(3.5 ks / m) ~ 5.6e4 rad/s; its velocity amplitude is at most mu g / that ~ 5e-5 m/s,
  // i.e. 7e-4 of v_f.  Tolerance 1 %.
  const auto& q = e.particles();
  const std::size_t i = test::index_of(q, 7);
  const double vf = 5.0 / 7.0 * v0;
  CHECK(q.v[i].x() == Approx(vf).epsilon(0.01));
  CHECK(q.w[i].y() * R == Approx(vf).epsilon(0.01));
  // No lateral motion or spin about other axes can appear (all forces lie in the x-z plane).
  CHECK(std::abs(q.v[i].y()) <= 1e-12 * v0);
  CHECK(std::abs(q.w[i].x()) + std::abs(q.w[i].z()) <= 1e-12 * v0 / R);
  // Conservation law behind 5/7: angular momentum about the contact point, m v R + I w
  // (friction passes through the contact point, the normal force and weight are vertical).
  // Same 1 % tolerance as above.
  const double I = 0.4 * m * R * R;
  CHECK(m * q.v[i].x() * R + I * q.w[i].y() == Approx(m * v0 * R).epsilon(0.01));
}
