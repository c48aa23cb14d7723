#pragma once
// PFC linear parallel bond (physics.md §5; Potyondy & Cundall 2004): a disc of cement of
// radius Rb = lambda * min(R1, R2) on the contact plane, acting in parallel with the
// linear contact. Incremental force and moment (compression positive, acting on body 2):
//   Fn <- Fn - kn_b A dn        Fs <- Fs - ks_b A ds
//   Mt <- Mt - ks_b J dth_t     Mb <- Mb - kn_b I dth_b
// with A = pi Rb^2, I = pi Rb^4 / 4, J = pi Rb^4 / 2, kn_b = E_b / (R1 + R2) [Pa/m],
// ks_b = kn_b / kratio_b. Peripheral stresses (tension positive):
//   sigma = -Fn/A + beta |Mb| Rb / I,   tau = |Fs|/A + beta |Mt| Rb / J
// The pair is always ordered by global id (body 1 the lower), so n and the sign of the
// twisting moment about it are fixed for the bond's life.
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

// 112 B: every intact bond is read and written each step, so its size is memory traffic.
struct BondState {
  Vec3 fs = Vec3::Zero();  // shear force on body 2 [N]
  Vec3 mb = Vec3::Zero();  // bending moment on body 2, in the contact plane [N m]
  double mt = 0.0;         // twisting moment on body 2 about n [N m] (the moment vector is mt n)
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
  s.tau = b.fs.norm() / A + beta * std::abs(b.mt) * b.radius / J;
  const double ten = strength * b.ten;
  s.tau_c = strength * b.coh - std::min(sn, ten) * tan_phi;
  return s;
}

// The break test of update_bond, the same decisions as comparing bond_stresses() with the
// strengths, without square roots or divisions (the hottest bonded code: W2 updates ~400k
// bonds per step). Multiplying each criterion by A R > 0 (R/I = 4/(A R), R/J = 2/(A R)):
//   tension  -Fn/A + 4 beta |Mb| / (A R) >= sigma_c   <=>  4 beta |Mb| >= (sigma_c A + Fn) R
//   shear    |Fs|/A + 2 beta |Mt| / (A R) >= tau_c    <=>  |Fs| R >= tau_c A R - 2 beta |Mt|
// with tau_c A = c A - min(-Fn, sigma_c A) tan(phi); each is true when its right side is
// <= 0, else compared squared.
inline BondStatus bond_check(const BondState& b, double beta, double tan_phi, double strength) {
  const double R = b.radius;
  const double A = std::numbers::pi * R * R;
  const double ten_A = strength * b.ten * A;
  const double rhs_t = (ten_A + b.fn) * R;
  const double lhs_t = 4.0 * beta;
  if (rhs_t <= 0.0 || lhs_t * lhs_t * b.mb.squaredNorm() >= rhs_t * rhs_t) return BondStatus::kTension;
  const double tau_c_A = strength * b.coh * A - std::min(-b.fn, ten_A) * tan_phi;
  const double rhs_s = tau_c_A * R - 2.0 * beta * std::abs(b.mt);
  if (rhs_s <= 0.0 || b.fs.squaredNorm() * (R * R) >= rhs_s * rhs_s) return BondStatus::kShear;
  return BondStatus::kIntact;
}

// One step of the bond law. dd = relative displacement of body 2 w.r.t. body 1 at the
// contact point over the step; dth = (w2 - w1) dt; twist = mean spin about n times dt
// (carries the stored vectors round with the contact frame). `stiffness` and `strength`
// scale kn_b, ks_b and sigma_c, c (temperature-dependent laws; 1 = as installed).
// Returns the new status.
inline BondStatus update_bond(BondState& b, const Vec3& n, const Vec3& dd, const Vec3& dth, double twist, double beta,
                              double tan_phi, double stiffness = 1.0, double strength = 1.0) {
  const double R2 = b.radius * b.radius;
  const double A = std::numbers::pi * R2, I = 0.25 * A * R2, J = 2.0 * I;
  // Follow the contact frame: keep the stored vectors in the current plane. The normal turns
  // by ~1e-6 rad per step, so dropping the out-of-plane part shortens them by ~1e-12 per
  // step (1e-6 over a million steps), well inside the bond strength scatter; restoring the
  // length would cost a square root and a division per vector per bond per step.
  project_to_plane_fast(b.fs, n);
  rotate_about_normal(b.fs, n, twist);
  project_to_plane_fast(b.mb, n);
  rotate_about_normal(b.mb, n, twist);
  const double ddn = dd.dot(n);
  const Vec3 dds = dd - ddn * n;
  const double dthn = dth.dot(n);
  const Vec3 dthb = dth - dthn * n;
  const double kn = stiffness * b.kn, ks = stiffness * b.ks;
  b.fn -= kn * A * ddn;
  b.fs -= ks * A * dds;
  b.mt -= ks * J * dthn;
  b.mb -= kn * I * dthb;
  b.status = bond_check(b, beta, tan_phi, strength);
  return b.status;
}

}  // namespace rockdem
