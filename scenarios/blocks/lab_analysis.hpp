#pragma once
// Reading lab-test curves the way rock mechanics does (physics.md §12.3-12.4): peak
// strength, Young's modulus (tangent over 40-60 % of peak by least squares, and secant
// at 50 %), Poisson's ratio over the same window, and the Mohr-Coulomb envelope
// sigma1 = sigma_c' + q sigma3 fitted over confinements.
#include <vector>

namespace rockdem {

struct CurvePoint {
  double strain_axial;   // compression positive
  double stress_axial;   // compression positive [Pa]
  double strain_radial;  // expansion positive
};

struct ElasticResult {
  double peak = 0, peak_strain = 0;
  double e_tangent = 0, e_secant = 0, poisson = 0;
  bool valid = false;  // enough pre-peak points in the window
};

ElasticResult analyse_curve(const std::vector<CurvePoint>& c);

struct MohrCoulombFit {
  double sigma_c = 0, q = 0;      // intercept [Pa] and slope of sigma1 vs sigma3
  double friction_angle_deg = 0;  // asin((q-1)/(q+1))
  double cohesion = 0;            // sigma_c / (2 sqrt q) [Pa]
  double r2 = 0;                  // coefficient of determination
  bool valid = false;             // at least two distinct confinements
};

MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3, const std::vector<double>& sigma1);

}  // namespace rockdem
