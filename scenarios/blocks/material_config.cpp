#include "scenarios/blocks/material_config.hpp"

#include <fmt/format.h>

namespace rockdem {

BondParams read_bond_params(Config& cfg, std::uint64_t seed) {
  BondParams b;
  // Defaults: Pan et al. (2024), Appl. Sci. 14, 2258, Table 2 (E_p, k_p, C_p, sigma_p, phi_p, R_sd, theta_b).
  b.emod = cfg.get_double("bond.emod", 1.2e9, Range::positive());
  b.kratio = cfg.get_double("bond.kratio", 1.0, Range::positive());
  b.ten = cfg.get_double("bond.tensile_strength", 8.32e6, Range::positive());
  b.coh = cfg.get_double("bond.cohesion", 16.64e6, Range::positive());
  b.fa_deg = cfg.get_double("bond.friction_angle", 75.0, {0.0, 90.0, true, false});
  b.rsd = cfg.get_double("bond.strength_sd_ratio", 0.42, Range::non_negative());
  b.correlated = cfg.get_bool("bond.correlated_strengths", false);
  b.strength_floor = cfg.get_double("bond.strength_floor", 1e-3, {0.0, 1.0, false, false});
  b.rmul = cfg.get_double("bond.radius_multiplier", 1.0, Range::positive());
  b.mcf = cfg.get_double("bond.moment_factor", 1.0, Range::between(0.0, 1.0));
  b.theta = cfg.get_double("bond.theta_b", 0.7, {0.0, 1.0, false, true});
  const std::string mode = cfg.get_choice("bond.theta_b_mode", "bonded_fraction",
                                          {"bonded_fraction", "radius_multiplier", "moment_factor"});
  b.mode = mode == "bonded_fraction"     ? ThetaMode::kBondedFraction
           : mode == "radius_multiplier" ? ThetaMode::kRadiusMultiplier
                                         : ThetaMode::kMomentFactor;
  b.gap = cfg.get_double("bond.install_gap", 0.0, Range::non_negative());
  // Relative to the pair's size, for polydisperse packings (W2: 0.05, pairs within 1.05 (R1 + R2)).
  // Below 1: a gap as wide as the two balls is no contact any more.
  b.gap_ratio = cfg.get_double("bond.install_gap_ratio", 0.0, {0.0, 1.0, true, false});
  if (b.gap > 0.0 && b.gap_ratio > 0.0)
    throw ConfigError(
        fmt::format("{}: key 'bond.install_gap_ratio' = {}: give either it or bond.install_gap = {}, "
                    "not both",
                    cfg.source(), b.gap_ratio, b.gap));
  b.seed = seed;
  return b;
}

}  // namespace rockdem
