#pragma once
// The members of BondState that persist, listed once. A bond travels between ranks as
// doubles (parallel/migrate.cpp) and is stored as one column per member in checkpoints
// (io/checkpoint/write_state.cpp, io/checkpoint/restore.cpp); both walk these lists, so a
// new member is one line here, and the static_assert below makes sure that line is not
// forgotten. The names are the checkpoint's dataset names (/bonds/<name>): changing them or
// the lists changes the file, so bump kCheckpointLayoutVersion
// (io/checkpoint/checkpoint.hpp) with it.
#include <array>
#include <cstddef>
#include <vector>

#include "core/parallel_bond.hpp"

namespace rockdem {

struct BondVec3Field {
  const char* name;
  Vec3 BondState::*member;
};
struct BondRealField {
  const char* name;
  double BondState::*member;
};

inline constexpr std::array<BondVec3Field, 2> kBondVec3Fields{{
    {"shear_force", &BondState::fs},
    {"bend_moment", &BondState::mb},
}};
inline constexpr std::array<BondRealField, 7> kBondRealFields{{
    {"twist_moment", &BondState::mt},
    {"normal_force", &BondState::fn},
    {"radius", &BondState::radius},
    {"kn", &BondState::kn},
    {"ks", &BondState::ks},
    {"tensile_strength", &BondState::ten},
    {"cohesion", &BondState::coh},
}};
// The one member that is not a double: BondStatus, stored as its uint8 code.
inline constexpr const char* kBondStatusField = "status";

// Fails when a member is added, so that it gets its entry above (and a new layout version).
static_assert(sizeof(BondState) == 2 * sizeof(Vec3) + 7 * sizeof(double) + 8,
              "BondState changed: update core/bond_state_fields.hpp and bump kCheckpointLayoutVersion");

// Number of doubles append_bond_state writes.
inline constexpr std::size_t kBondStateDoubles = 3 * kBondVec3Fields.size() + kBondRealFields.size() + 1;

// Every member as doubles, in list order, then the status code.
inline void append_bond_state(const BondState& b, std::vector<double>& out) {
  for (const BondVec3Field& f : kBondVec3Fields) {
    const Vec3& v = b.*f.member;
    out.insert(out.end(), {v.x(), v.y(), v.z()});
  }
  for (const BondRealField& f : kBondRealFields) out.push_back(b.*f.member);
  out.push_back(static_cast<double>(b.status));
}

// The inverse of append_bond_state; returns the position after the bond.
inline const double* read_bond_state(const double* in, BondState& b) {
  for (const BondVec3Field& f : kBondVec3Fields) {
    b.*f.member = Vec3(in[0], in[1], in[2]);
    in += 3;
  }
  for (const BondRealField& f : kBondRealFields) b.*f.member = *in++;
  b.status = static_cast<BondStatus>(static_cast<int>(*in++));
  return in;
}

}  // namespace rockdem
