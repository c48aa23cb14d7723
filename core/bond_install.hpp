#pragma once
// Installing parallel bonds on the current contacts (physics.md §3.7 step 5): every
// listed ball-ball pair whose gap is within params.install_gap(R1, R2) (an absolute gap,
// or a ratio of R1 + R2) and that is in the bonded fraction gets a fresh bond with zero
// force (locked-in linear forces stay). Pairs already bonded keep their bond. Wall
// contacts are never bonded. Rank-local; returns the bonds added.
//
// Only listed pairs can be bonded: the caller must make sure the lists hold every pair
// within the install gap (Engine::install_bonds rebuilds them, with a wider skin if needed).
#include "core/bond_params.hpp"
#include "core/contact_lists.hpp"
#include "core/particles.hpp"

namespace rockdem {

long install_bonds(const ParticleStore& p, PairList& pl, const BondParams& params);

// The largest gap the install rule accepts among balls of radius <= rmax [m]: how far
// beyond contact the neighbour lists must reach at installation.
inline double install_reach(const BondParams& params, double rmax) { return params.install_gap(rmax, rmax); }

}  // namespace rockdem
