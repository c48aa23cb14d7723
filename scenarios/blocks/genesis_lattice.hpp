#pragma once
// The cubic lattice a genesis places its balls on (Container::generate), enumerated without
// storing it: a site is inside the container when its layer (z) and its place in the
// cross-section (x, y) are both inside, so the sites are the valid layers times the valid
// cross-section points, numbered in (layer, y, x) order. Memory is one cross-section, not the
// model: a rank can reach any site by its index, and build only its own share of the sites.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

class GenesisLattice {
 public:
  // Sites lo + a (i, j, k) for i < nx, j < ny, k < nz; `inside` tests a site's position.
  GenesisLattice(double a, const Vec3& lo, int nx, int ny, int nz, const std::function<bool(const Vec3&)>& inside);
  long sites() const { return static_cast<long>(layers_.size()) * static_cast<long>(cross_.size()); }
  // Position of site s (0 <= s < sites()), computed as lo + a (i, j, k).
  Vec3 site(long s) const;

 private:
  double a_;
  Vec3 lo_;
  int nx_;
  std::vector<int> layers_;           // k of the valid layers
  std::vector<std::uint32_t> cross_;  // i + nx j of the valid cross-section points
};

}  // namespace rockdem
