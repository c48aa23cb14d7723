#pragma once
// Parameters of the parallel bonds of a material and how bonds are installed.
//
// theta_b, the paper's "adhesion ratio" (Pan et al. 2024, Table 2: 0.7), is ambiguous
// (physics.md §2, §16.1). Three readings are supported:
//   bonded_fraction     - a fraction theta_b of the eligible contacts is bonded (lambda = beta = 1);
//                         the default: Table 2's list matches the flat-joint parameter set,
//                         whose bonded fraction phi_B this is;
//   radius_multiplier   - every eligible contact is bonded with lambda = theta_b;
//   moment_factor       - every eligible contact is bonded with beta = theta_b.
// Strengths are drawn per bond from N(mean, (R_sd mean)^2), truncated by resampling at
// `strength_floor` x mean (physics.md §6), seeded by the pair of global ids so a specimen
// has the same strengths on any rank count.
#include <cstdint>
#include <string>

#include "core/parallel_bond.hpp"

namespace rockdem {

enum class ThetaMode { kBondedFraction, kRadiusMultiplier, kMomentFactor };

struct BondParams {
  double emod = 1.2e9;           // bond effective modulus E_b* [Pa]
  double kratio = 1.0;           // kn_b / ks_b
  double rmul = 1.0;             // lambda (radius multiplier)
  double mcf = 1.0;              // beta (moment contribution factor)
  double ten = 8.32e6;           // mean tensile strength [Pa]
  double coh = 16.64e6;          // mean cohesion [Pa]
  double fa_deg = 75.0;          // bond friction angle [deg]
  double rsd = 0.42;             // strength std / mean
  bool correlated = false;       // same normal draw for tensile strength and cohesion
  double strength_floor = 1e-3;  // resample draws below floor * mean
  double theta = 0.7;            // theta_b, read according to `mode`
  ThetaMode mode = ThetaMode::kBondedFraction;
  double gap = 0.0;        // install bonds on pairs with gap <= this [m] ...
  double gap_ratio = 0.0;  // ... or, when > 0, with gap <= gap_ratio (R1 + R2) instead
  std::uint64_t seed = 1;

  double tan_phi() const { return std::tan(fa_deg * 3.14159265358979323846 / 180.0); }
  double effective_rmul() const { return mode == ThetaMode::kRadiusMultiplier ? theta : rmul; }
  double effective_mcf() const { return mode == ThetaMode::kMomentFactor ? theta : mcf; }
  double bonded_fraction() const { return mode == ThetaMode::kBondedFraction ? theta : 1.0; }
  // The largest gap [m] at which balls of radii r1, r2 are bonded. The relative rule scales
  // with the pair (benchmarks.md's W2: every pair within 1.05 (R1 + R2)); the absolute one
  // is PFC's pb "gap" of the bond installation.
  double install_gap(double r1, double r2) const { return gap_ratio > 0.0 ? gap_ratio * (r1 + r2) : gap; }
};

// Whether the pair (a, b), a < b, is among the bonded fraction, and its strengths.
bool pair_selected(const BondParams& p, std::int64_t a, std::int64_t b);
// A fresh bond between balls of radii r1, r2 (r2 = 0 for none; bonds are ball-ball only).
BondState make_bond(const BondParams& p, std::int64_t a, std::int64_t b, double r1, double r2);

}  // namespace rockdem
