#include "core/bond_params.hpp"

#include <algorithm>

#include "core/rng.hpp"

namespace rockdem {

namespace {
std::uint64_t pair_id(std::int64_t a, std::int64_t b) {
  return rng::mix(static_cast<std::uint64_t>(a) * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(b));
}

// Truncated Gaussian by resampling: draws from successive streams until one is above the floor.
double draw_strength(const BondParams& p, double mean, std::uint64_t id, std::uint64_t stream0) {
  for (std::uint64_t k = 0; k < 64; ++k) {
    const double v = mean * (1.0 + p.rsd * rng::normal(p.seed, id, stream0 + 16 * k));
    if (v > p.strength_floor * mean) return v;
  }
  return p.strength_floor * mean;
}
}  // namespace

bool pair_selected(const BondParams& p, std::int64_t a, std::int64_t b) {
  const double f = p.bonded_fraction();
  if (f >= 1.0) return true;
  return rng::uniform(p.seed, pair_id(a, b), 1000) < f;
}

BondState make_bond(const BondParams& p, std::int64_t a, std::int64_t b, double r1, double r2) {
  BondState s;
  const std::uint64_t id = pair_id(std::min(a, b), std::max(a, b));
  s.radius = p.effective_rmul() * std::min(r1, r2);
  s.kn = p.emod / (r1 + r2);
  s.ks = s.kn / p.kratio;
  s.ten = draw_strength(p, p.ten, id, 1);
  s.coh = draw_strength(p, p.coh, id, p.correlated ? 1 : 2);
  if (p.correlated) s.coh = s.ten * (p.coh / p.ten);
  return s;
}

}  // namespace rockdem
