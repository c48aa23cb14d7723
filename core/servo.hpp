#pragma once
// Servo control of a wall's normal velocity (physics.md §10.2):
//   v = G (sigma_measured - sigma_target),   G = alpha A / (sum_c kn dt)
// One step at v changes the wall stress by sum_c kn v dt / A = alpha * error, so alpha < 1
// limits each correction to a fraction of the error. Positive v moves the wall away
// from the specimen. A wall touching nothing approaches at v_max.
#include <algorithm>
#include <cmath>

namespace rockdem {

struct ServoParams {
  double target = 0.0;  // target stress, compression positive [Pa]
  double alpha = 0.5;   // relaxation factor
  double v_max = 0.1;   // speed limit [m/s]
};

inline double servo_velocity(const ServoParams& sp, double sigma, double area, double k_sum, double dt) {
  if (k_sum <= 0.0) return sp.target > 0.0 ? -sp.v_max : 0.0;
  const double v = sp.alpha * area / (k_sum * dt) * (sigma - sp.target);
  return std::clamp(v, -sp.v_max, sp.v_max);
}

}  // namespace rockdem
