// The genesis lattice enumerated by layers and cross-section (scenarios/blocks/genesis_lattice.hpp)
// against the plain 3-D enumeration of the same sites: the same sites in the same order, bit
// for bit, for a cylinder's inside test.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "scenarios/blocks/genesis_lattice.hpp"

using namespace rockdem;

TEST_CASE("genesis lattice: layers x cross-section are the 3-D sites inside, in (k, j, i) order", "[pack]") {
  const double a = 0.7e-3, radius = 6e-3, height = 5e-3, m = 0.5 * a;
  const Vec3 lo(-radius + m, -radius + m, m);
  const int nx = static_cast<int>(std::floor((2 * radius - 2 * m) / a)) + 1;
  const int nz = static_cast<int>(std::floor((height - 2 * m) / a)) + 1;
  auto inside = [&](const Vec3& x) {
    return x.z() >= 0.999 * m && x.z() <= height - 0.999 * m && std::hypot(x.x(), x.y()) <= radius - 0.999 * m;
  };
  std::vector<Vec3> brute;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x = lo + a * Vec3(i, j, k);
        if (inside(x)) brute.push_back(x);
      }
  const GenesisLattice lat(a, lo, nx, nx, nz, inside);
  REQUIRE(lat.sites() == static_cast<long>(brute.size()));
  REQUIRE(brute.size() > 1000);
  for (long s = 0; s < lat.sites(); ++s) REQUIRE(lat.site(s) == brute[static_cast<std::size_t>(s)]);
}
