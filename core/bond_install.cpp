#include "core/bond_install.hpp"

#include <cmath>

namespace rockdem {

long install_bonds(const ParticleStore& p, PairList& pl, const BondParams& params) {
  if (pl.bond.size() != pl.j.size()) pl.bond.assign(pl.j.size(), -1);
  long added = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) {
      if (pl.bond[k] >= 0) continue;
      const std::uint32_t j = pl.j[k];
      const double gap = (p.x[j] - p.x[i]).norm() - p.r[i] - p.r[j];
      if (gap > params.install_gap(p.r[i], p.r[j])) continue;
      if (!pair_selected(params, p.gid[i], p.gid[j])) continue;
      pl.bond[k] = static_cast<std::int32_t>(pl.bonds.size());
      pl.bonds.push_back(make_bond(params, p.gid[i], p.gid[j], p.r[i], p.r[j]));
      ++added;
    }
  }
  return added;
}

}  // namespace rockdem
