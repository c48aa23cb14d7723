#pragma once
// Stable timestep (physics.md §11.2). For each owned particle the translational and
// rotational limits sqrt(m / sum k) and sqrt(I / sum ks r^2) are taken over every
// listed candidate contact (a conservative superset of the touching ones), then
// multiplied by a safety factor. Returns +inf when no particle has a candidate.
#include "core/contact_lists.hpp"
#include "core/particles.hpp"

namespace rockdem {

double critical_timestep(const ParticleStore& p, const PairList& pl, const WallPairList& wl);

}  // namespace rockdem
