#pragma once
// The rank-comparison tests' specimen: a jittered cubic lattice of n^3 sites at spacing a,
// radii 0.48-0.53 a (about half the axis neighbours touch), jitter +-0.025 a, all drawn from
// the site's gid (counter-RNG stream `stream`, keys 1-4), so every rank count builds the
// same particles. Each rank adds the sites with gid % size == rank; `add(gid, x, r, k)` is
// called for them (k: the layer).
#include <cstdint>

#include "core/rng.hpp"
#include "core/vec.hpp"
#include "parallel/comm.hpp"

namespace rockdem_test {

template <class Add>
void for_each_lattice_site(const rockdem::Comm& c, int n, double a, Add&& add, std::uint64_t stream = 7) {
  using rockdem::Vec3;
  namespace rng = rockdem::rng;
  long g = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++g) {
        if (g % c.size != c.rank) continue;
        const auto u = static_cast<std::uint64_t>(g);
        const Vec3 x = a * Vec3(i + 0.5, j + 0.5, k + 0.5) + 0.05 * a *
                                                                 Vec3(rng::uniform(stream, u, 1) - 0.5,
                                                                      rng::uniform(stream, u, 2) - 0.5,
                                                                      rng::uniform(stream, u, 3) - 0.5);
        const double r = 0.5 * a * (0.96 + 0.1 * rng::uniform(stream, u, 4));
        add(g, x, r, k);
      }
}

}  // namespace rockdem_test
