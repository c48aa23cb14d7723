#pragma once
// Neighbour search with a uniform cell grid (cell size >= 2 r_max + skin), producing
// the pair lists of contact_lists.hpp. History is carried over by matching the partner
// global id in the owner's history (a short linear scan: a particle has ~10 entries).
#include <span>

#include "core/contact_lists.hpp"
#include "core/linear_contact.hpp"
#include "core/particles.hpp"
#include "core/walls.hpp"

namespace rockdem {

struct NeighborStats {
  std::size_t pairs = 0;
  std::size_t wall_pairs = 0;
  std::size_t cells = 0;
};

// Build the ball-ball list over owned and ghost particles of `p`.
NeighborStats build_pair_list(const ParticleStore& p, double skin, const LinearContactParams& law,
                              const ContactHistory& hist, PairList& out);

// Build the ball-wall list for owned particles.
void build_wall_list(const ParticleStore& p, double skin, std::span<const Wall> walls, const LinearContactParams& law,
                     const ContactHistory& hist, WallPairList& out);

// Extract the active history of both lists into per-particle CSR form.
void extract_history(const ParticleStore& p, const PairList& pairs, const WallPairList& wpairs, ContactHistory& hist);

// Brute-force reference used by the tests: all (i, j) with i owned, gid_i < gid_j and
// distance < r_i + r_j + skin.
std::vector<std::pair<GlobalId, GlobalId>> brute_force_pairs(const ParticleStore& p, double skin);

}  // namespace rockdem
