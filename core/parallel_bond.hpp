#pragma once
// PFC linear parallel bond (physics.md §5; Potyondy & Cundall 2004): a disc of cement of
// radius Rb = lambda * min(R1, R2) on the contact plane, acting in parallel with the
// linear contact. Incremental force and moment (compression positive, acting on body 2):
//   Fn <- Fn - kn_b A dn        Fs <- Fs - ks_b A ds
//   Mt <- Mt - ks_b J dth_t     Mb <- Mb - kn_b I dth_b
// with A = pi Rb^2, I = pi Rb^4 / 4, J = pi Rb^4 / 2, kn_b = E_b / (R1 + R2) [Pa/m],
// ks_b = kn_b / kratio_b. Peripheral stresses (tension positive):
//   sigma = -Fn/A + beta |Mb| Rb / I,   tau = |Fs|/A + beta |Mt| Rb / J
// Breaks in tension when sigma >= sigma_c, else in shear when tau >= c - sn tan(phi),
// sn = -Fn/A capped at sigma_c. A broken bond carries nothing; the contact goes on as a
// linear frictional contact.
//
// Reads: the contact normal, the relative displacement and rotation increments of the
// step. Writes: the bond's force and moment (in BondState) and its status.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/linear_contact.hpp"
#include "core/vec.hpp"

namespace rockdem {

enum class BondStatus : std::uint8_t { kIntact = 3, kTension = 1, kShear = 2 };  // PFC pb_state values

struct BondState {
  Vec3 fs = Vec3::Zero();  // shear force on body 2 [N]
  Vec3 mt = Vec3::Zero();  // twisting moment on body 2, along n [N m]
  Vec3 mb = Vec3::Zero();  // bending moment on body 2, in the contact plane [N m]
  double fn = 0.0;         // normal force, compression positive [N]
  double radius = 0.0;     // bond radius Rb [m]
  double kn = 0.0;         // normal stiffness per area [Pa/m]
  double ks = 0.0;         // shear stiffness per area [Pa/m]
  double ten = 0.0;        // tensile strength sigma_c [Pa]
  double coh = 0.0;        // cohesion c [Pa]
  BondStatus status = BondStatus::kIntact;

  double area() const { return std::numbers::pi * radius * radius; }
  double inertia() const { return 0.25 * std::numbers::pi * radius * radius * radius * radius; }
  double polar() const { return 2.0 * inertia(); }
};

struct BondStresses {
  double sigma;  // peak normal stress, tension positive [Pa]
  double tau;    // peak shear stress [Pa]
  double tau_c;  // shear strength under the current normal stress [Pa]
};

// `strength` scales sigma_c and c (a temperature-dependent law; 1 = as drawn).
inline BondStresses bond_stresses(const BondState& b, double beta, double tan_phi, double strength = 1.0) {
  const double A = b.area(), I = b.inertia(), J = b.polar();
  const double sn = -b.fn / A;
  BondStresses s;
  s.sigma = sn + beta * b.mb.norm() * b.radius / I;
  s.tau = b.fs.norm() / A + beta * b.mt.norm() * b.radius / J;
  const double ten = strength * b.ten;
  s.tau_c = strength * b.coh - std::min(sn, ten) * tan_phi;
  return s;
}

// The break test of update_bond, the same decisions as comparing bond_stresses() with the
// strengths, without square roots and with one division (the hottest bonded code: W2
// updates ~400k bonds per step). With a = 1/A, R/I = 4a/R and R/J = 2a/R:
//   tension  sn + 4 beta |Mb| a / R >= sigma_c   <=>  4 beta |Mb| a >= (sigma_c - sn) R
//   shear    |Fs| a + 2 beta |Mt| a / R >= tau_c <=>  |Fs| a R >= tau_c R - 2 beta |Mt| a
// each true when its right side is <= 0, else compared squared. |Mt| = |mtn| (Mt is kept
// along n).
inline BondStatus bond_check(const BondState& b, double mtn, double beta, double tan_phi, double strength) {
  const double R = b.radius;
  const double a = 1.0 / (std::numbers::pi * R * R);
  const double sn = -b.fn * a;
  const double ten = strength * b.ten;
  const double rhs_t = (ten - sn) * R;
  const double lhs_t = 4.0 * beta * a;
  if (rhs_t <= 0.0 || lhs_t * lhs_t * b.mb.squaredNorm() >= rhs_t * rhs_t) return BondStatus::kTension;
  const double tau_c = strength * b.coh - std::min(sn, ten) * tan_phi;
  const double rhs_s = tau_c * R - 2.0 * beta * std::abs(mtn) * a;
  if (rhs_s <= 0.0 || b.fs.squaredNorm() * (a * R) * (a * R) >= rhs_s * rhs_s) return BondStatus::kShear;
  return BondStatus::kIntact;
}

// One step of the bond law. dd = relative displacement of body 2 w.r.t. body 1 at the
// contact point over the step; dth = (w2 - w1) dt; twist = mean spin about n times dt
// (carries the stored vectors round with the contact frame). `stiffness` and `strength`
// scale kn_b, ks_b and sigma_c, c (temperature-dependent laws; 1 = as installed).
// Returns the new status.
inline BondStatus update_bond(BondState& b, const Vec3& n, const Vec3& dd, const Vec3& dth, double twist,
                              double beta, double tan_phi, double stiffness = 1.0, double strength = 1.0) {
  const double R2 = b.radius * b.radius;
  const double A = std::numbers::pi * R2, I = 0.25 * A * R2, J = 2.0 * I;
  // Follow the contact frame: keep the stored vectors in (or along) the current plane.
  project_to_plane(b.fs, n);
  rotate_about_normal(b.fs, n, twist);
  project_to_plane(b.mb, n);
  rotate_about_normal(b.mb, n, twist);
  const double ddn = dd.dot(n);
  const Vec3 dds = dd - ddn * n;
  const double dthn = dth.dot(n);
  const Vec3 dthb = dth - dthn * n;
  const double kn = stiffness * b.kn, ks = stiffness * b.ks;
  const double mtn = b.mt.dot(n) - ks * J * dthn;
  b.fn -= kn * A * ddn;
  b.fs -= ks * A * dds;
  b.mt = mtn * n;
  b.mb -= kn * I * dthb;
  b.status = bond_check(b, mtn, beta, tan_phi, strength);
  return b.status;
}

}  // namespace rockdem
