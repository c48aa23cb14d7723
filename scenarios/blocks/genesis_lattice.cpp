#include "scenarios/blocks/genesis_lattice.hpp"

namespace rockdem {

GenesisLattice::GenesisLattice(double a, const Vec3& lo, int nx, int ny, int nz,
                               const std::function<bool(const Vec3&)>& inside)
    : a_(a), lo_(lo), nx_(nx) {
  // A container's inside test separates into z (the layers) and x, y (the cross-section), and
  // lo + a (i, j, k) computes each coordinate on its own: a cross-section point is tested in the
  // middle layer, a layer at the first valid cross-section point, with the very values the
  // full 3-D test would see.
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (inside(lo + a * Vec3(i, j, nz / 2))) cross_.push_back(static_cast<std::uint32_t>(i + nx * j));
  if (cross_.empty()) return;
  const std::uint32_t c0 = cross_.front();
  for (int k = 0; k < nz; ++k)
    if (inside(lo + a * Vec3(static_cast<int>(c0 % nx), static_cast<int>(c0 / nx), k))) layers_.push_back(k);
}

Vec3 GenesisLattice::site(long s) const {
  const long n2 = static_cast<long>(cross_.size());
  const std::uint32_t c = cross_[static_cast<std::size_t>(s % n2)];
  const int k = layers_[static_cast<std::size_t>(s / n2)];
  return lo_ + a_ * Vec3(static_cast<int>(c % static_cast<std::uint32_t>(nx_)), static_cast<int>(c / nx_), k);
}

}  // namespace rockdem
