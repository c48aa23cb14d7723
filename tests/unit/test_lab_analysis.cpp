// The lab-curve readings against curves whose answers are known in closed form.
#include <catch2/catch.hpp>

#include <cmath>

#include "scenarios/blocks/lab_analysis.hpp"

using namespace rockdem;

TEST_CASE("a linear-elastic curve gives back its modulus, Poisson ratio and peak", "[analysis]") {
  // sigma = E eps up to the peak at eps_p, then softening; radial strain = nu * eps.
  const double E = 26.64e9, nu = 0.2, eps_p = 2.2e-3;
  std::vector<CurvePoint> c;
  for (int k = 0; k <= 200; ++k) {
    const double eps = 3e-3 * k / 200.0;
    const double s = eps <= eps_p ? E * eps : E * eps_p * (1.0 - 50.0 * (eps - eps_p));
    c.push_back({eps, s, nu * eps});
  }
  const ElasticResult r = analyse_curve(c);
  REQUIRE(r.valid);
  CHECK(r.e_tangent == Approx(E).epsilon(1e-9));
  CHECK(r.e_secant == Approx(E).epsilon(1e-9));
  CHECK(r.poisson == Approx(nu).epsilon(1e-9));
  // The sampled peak is the grid point at or just below eps_p (grid step 1.5e-5).
  CHECK(r.peak == Approx(E * eps_p).epsilon(0.01));
}

TEST_CASE("Mohr-Coulomb fit recovers cohesion and friction angle", "[analysis]") {
  // sigma1 = sigma_c + q sigma3 with q = (1 + sin phi)/(1 - sin phi), sigma_c = 2 c sqrt(q).
  const double phi = 51.14 * M_PI / 180.0, c = 12e6;
  const double q = (1 + std::sin(phi)) / (1 - std::sin(phi)), sc = 2 * c * std::sqrt(q);
  std::vector<double> s3{0, 5e6, 10e6, 20e6}, s1;
  for (double x : s3) s1.push_back(sc + q * x);
  const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
  REQUIRE(f.valid);
  CHECK(f.friction_angle_deg == Approx(51.14).epsilon(1e-9));
  CHECK(f.cohesion == Approx(c).epsilon(1e-9));
  CHECK(f.r2 == Approx(1.0).epsilon(1e-12));
  // One confinement only: no envelope.
  CHECK_FALSE(fit_mohr_coulomb({0}, {sc}).valid);
}
