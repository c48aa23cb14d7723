#pragma once
// History of one unbonded contact: what must survive between steps, neighbour
// rebuilds, migration and checkpoints.
#include "core/vec.hpp"

namespace rockdem {

struct ContactState {
  Vec3 fs = Vec3::Zero();  // linear shear force acting on body 2 [N]
  double fn = 0.0;         // linear normal force, compression positive [N] (for output)
  bool active() const { return fn != 0.0 || fs.squaredNorm() != 0.0; }
};

// History entry stored with the particle that owns the contact (the lower global id,
// or the particle itself for a wall contact). Wall partners are encoded as -(wall+1).
struct PartnerHistory {
  GlobalId partner = 0;
  ContactState state;
};

inline GlobalId wall_partner_id(int wall) { return -static_cast<GlobalId>(wall) - 1; }

}  // namespace rockdem
