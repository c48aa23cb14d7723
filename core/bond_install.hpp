#pragma once
// Installing parallel bonds on the current contacts (physics.md §3.7 step 5): every
// listed ball-ball pair with gap <= params.gap that is in the bonded fraction gets a
// fresh bond with zero force (locked-in linear forces stay). Pairs already bonded keep
// their bond. Wall contacts are never bonded. Rank-local; returns the bonds added.
#include "core/bond_params.hpp"
#include "core/contact_lists.hpp"
#include "core/particles.hpp"

namespace rockdem {

long install_bonds(const ParticleStore& p, PairList& pl, const BondParams& params);

}  // namespace rockdem
