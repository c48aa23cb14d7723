// Cell-list neighbour search (core/neighbor_build.hpp, physics.md §3.4) against an O(n^2)
// reference, history carry-over by global id, and the owner rule with ghosts.
// All comparisons are exact (sets of integer id pairs): the cell search and the reference
// evaluate the same floating-point predicate d^2 < (r_i + r_j + skin)^2, so no tolerance.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "core/neighbor_build.hpp"
#include "core/rng.hpp"

using namespace rockdem;

namespace {

using PairSet = std::vector<std::pair<GlobalId, GlobalId>>;

// Random polydisperse packing: radii uniform in [0.5, 0.83] mm (the study's range),
// centres uniform in a cube sized for a solid fraction `phi` (phi > 0.5 gives many
// overlaps), gids a random permutation of [100, 100 + n) so gid order != storage order.
// Optionally a few far-flung particles, which stretch the bounding box and make the grid
// coarsen its cells (the 8-cells-per-particle cap).
ParticleStore random_packing(std::size_t n, std::uint64_t seed, double phi, bool outliers) {
  const double rmin = 0.5e-3, rmax = 0.83e-3;
  double vol = 0.0;
  std::vector<double> radius(n);
  for (std::size_t k = 0; k < n; ++k) {
    radius[k] = rmin + (rmax - rmin) * rng::uniform(seed, k, 0);
    vol += 4.0 / 3.0 * 3.141592653589793 * radius[k] * radius[k] * radius[k];
  }
  const double L = std::cbrt(vol / phi);
  std::vector<GlobalId> ids(n);
  std::iota(ids.begin(), ids.end(), GlobalId{100});
  std::mt19937_64 gen(seed);
  std::shuffle(ids.begin(), ids.end(), gen);
  ParticleStore p;
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 x(L * rng::uniform(seed, k, 1), L * rng::uniform(seed, k, 2), L * rng::uniform(seed, k, 3));
    if (outliers && k % 97 == 5) x += Vec3(40.0 * L, -25.0 * L, 10.0 * L) * rng::uniform(seed, k, 4);
    p.add_owned(ids[k], x, radius[k], 2650.0);
  }
  return p;
}

PairSet listed_pairs(const ParticleStore& p, const PairList& pl) {
  PairSet out;
  REQUIRE(pl.offset.size() == p.n_owned + 1);
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) out.emplace_back(p.gid[i], p.gid[pl.j[k]]);
  std::sort(out.begin(), out.end());
  return out;
}

// Independent reference (does not use the library's brute_force_pairs): all pairs with the
// lower-gid end owned and centre distance below r_i + r_j + skin.
PairSet reference_pairs(const ParticleStore& p, double skin) {
  PairSet out;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = 0; b < p.size(); ++b) {
      if (a == b) continue;
      const std::size_t lo = p.gid[a] < p.gid[b] ? a : b, hi = lo == a ? b : a;
      if (lo != a) continue;  // visit each unordered pair once, from its lower-gid end
      if (lo >= p.n_owned) continue;
      const double cut = p.r[lo] + p.r[hi] + skin;
      if ((p.x[hi] - p.x[lo]).squaredNorm() < cut * cut) out.emplace_back(p.gid[lo], p.gid[hi]);
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("cell-list pairs equal brute force on random polydisperse packings", "[neighbor]") {
  LinearContactParams law;  // emod mode: kn from the radii
  law.emod = 1.2e9;
  law.kratio = 1.5;
  const std::size_t sizes[] = {300, 1200, 3000};
  const double skins[] = {0.0, 2.0e-5, 1.0e-4, 5.0e-4};
  std::uint64_t seed = 11;
  for (std::size_t n : sizes)
    for (double skin : skins)
      for (bool outliers : {false, true}) {
        ++seed;
        // Alternate dense (overlapping) and loose packings.
        const double phi = (seed % 2) ? 0.62 : 0.3;
        const ParticleStore p = random_packing(n, seed, phi, outliers);
        INFO("n = " << n << ", skin = " << skin << ", outliers = " << outliers << ", seed = " << seed);
        ContactHistory hist;
        hist.clear(p.n_owned);
        PairList pl;
        const NeighborStats st = build_pair_list(p, skin, law, hist, pl);
        const PairSet got = listed_pairs(p, pl);
        const PairSet ref = reference_pairs(p, skin);
        REQUIRE(!ref.empty());
        CHECK(st.pairs == pl.size());
        CHECK(got == ref);
        CHECK(brute_force_pairs(p, skin) == ref);
        // No duplicates and stored with gid_i < gid_j (ownership rule).
        CHECK(std::adjacent_find(got.begin(), got.end()) == got.end());
        CHECK(std::all_of(got.begin(), got.end(), [](const auto& q) { return q.first < q.second; }));
        // Stiffness fixed at build from the radii (physics.md §4.1): exact same expression.
        bool stiff_ok = true, fresh = true;
        for (std::size_t i = 0; i < p.n_owned; ++i)
          for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) {
            const double kn = law.normal_stiffness(p.r[i], p.r[pl.j[k]]);
            stiff_ok = stiff_ok && pl.kn[k] == kn && pl.ks[k] == kn / law.kratio;
            fresh = fresh && !pl.state[k].active();
          }
        CHECK(stiff_ok);
        CHECK(fresh);  // empty history: every state starts at zero
      }
}

TEST_CASE("contact history follows the gid pair through a rebuild and a reordering", "[neighbor][history]") {
  LinearContactParams law;
  const double skin = 1.0e-4;
  ParticleStore p = random_packing(1500, 77, 0.6, false);
  std::vector<Wall> walls(1);
  walls[0].shape = PlaneWall{Vec3(0, 0, 0.3e-3), Vec3::UnitZ(), Vec3::Zero()};  // cuts the bottom layer
  ContactHistory hist;
  hist.clear(p.n_owned);
  PairList pl;
  WallPairList wl;
  build_pair_list(p, skin, law, hist, pl);
  build_wall_list(p, skin, walls, law, hist, wl);
  REQUIRE(pl.size() > 100);
  REQUIRE(wl.size() > 10);
  // Wall candidates: exactly the owned particles with gap < skin (overlap > -skin).
  std::size_t wall_ref = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) wall_ref += wall_geometry(walls[0].shape, p.x[i], p.r[i]).overlap > -skin;
  CHECK(wl.size() == wall_ref);

  // Markers: a unique shear force on every third touching pair (fn = 0 on some, to check
  // that a shear-only state still counts as active) and on every second touching wall pair.
  // Only touching contacts carry history in the engine, and a touching pair stays listed
  // after each end moves by less than skin/2 (below).
  auto marker = [](GlobalId a, GlobalId b) {
    return Vec3(static_cast<double>(a), static_cast<double>(b), 0.5 * static_cast<double>(a + b));
  };
  std::map<std::pair<GlobalId, GlobalId>, ContactState> expect;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) {
      if (k % 3 != 0) continue;
      const double rs = p.r[i] + p.r[pl.j[k]];
      if ((p.x[pl.j[k]] - p.x[i]).squaredNorm() >= rs * rs) continue;
      const GlobalId a = p.gid[i], b = p.gid[pl.j[k]];
      pl.state[k].fs = marker(a, b);
      pl.state[k].fn = (k % 2) ? 0.0 : 1.0 + static_cast<double>(k);
      expect[{a, b}] = pl.state[k];
    }
  std::map<GlobalId, ContactState> expect_wall;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::uint32_t k = wl.offset[i]; k < wl.offset[i + 1]; ++k) {
      if (k % 2 != 0) continue;
      if (wall_geometry(walls[wl.wall[k]].shape, p.x[i], p.r[i]).overlap <= 0.0) continue;
      wl.state[k].fs = Vec3(-1.0, static_cast<double>(p.gid[i]), 2.0);
      wl.state[k].fn = 3.0;
      expect_wall[p.gid[i]] = wl.state[k];
    }
  REQUIRE(expect.size() > 50);
  REQUIRE(expect_wall.size() > 5);

  extract_history(p, pl, wl, hist);
  // Only active states are kept.
  CHECK(hist.entries.size() == expect.size() + expect_wall.size());

  // Move every particle by less than skin/2 (so no marked pair can leave the list), then
  // reverse the storage order, permuting the per-particle history with it - what
  // migration/sorting does to both.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-0.2 * skin, 0.2 * skin);
  for (std::size_t i = 0; i < p.n_owned; ++i) p.x[i] += Vec3(u(gen), u(gen), u(gen)) / std::sqrt(3.0);
  const std::size_t n = p.n_owned;
  ParticleStore q;
  ContactHistory qh;
  qh.offset.assign(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t src = n - 1 - k;
    q.add_owned(p.gid[src], p.x[src], p.r[src], 2650.0);
    for (std::uint32_t h = hist.offset[src]; h < hist.offset[src + 1]; ++h) qh.entries.push_back(hist.entries[h]);
    qh.offset[k + 1] = static_cast<std::uint32_t>(qh.entries.size());
  }

  PairList pl2;
  WallPairList wl2;
  build_pair_list(q, skin, law, qh, pl2);
  build_wall_list(q, skin, walls, law, qh, wl2);
  long found = 0, wrong = 0, spurious = 0;
  for (std::size_t i = 0; i < q.n_owned; ++i)
    for (std::uint32_t k = pl2.offset[i]; k < pl2.offset[i + 1]; ++k) {
      const auto key = std::make_pair(q.gid[i], q.gid[pl2.j[k]]);
      const auto it = expect.find(key);
      if (it == expect.end()) {
        spurious += pl2.state[k].active();
        continue;
      }
      ++found;
      wrong += !(pl2.state[k].fs == it->second.fs && pl2.state[k].fn == it->second.fn);
    }
  CHECK(found == static_cast<long>(expect.size()));  // every marker found again
  CHECK(wrong == 0);                                 // on the same gid pair, bit-exact
  CHECK(spurious == 0);                              // and nowhere else
  long wfound = 0, wwrong = 0, wspurious = 0;
  for (std::size_t i = 0; i < q.n_owned; ++i)
    for (std::uint32_t k = wl2.offset[i]; k < wl2.offset[i + 1]; ++k) {
      const auto it = expect_wall.find(q.gid[i]);
      if (it == expect_wall.end()) {
        wspurious += wl2.state[k].active();
        continue;
      }
      ++wfound;
      wwrong += !(wl2.state[k].fs == it->second.fs && wl2.state[k].fn == it->second.fn);
    }
  CHECK(wfound == static_cast<long>(expect_wall.size()));
  CHECK(wwrong == 0);
  CHECK(wspurious == 0);
}

TEST_CASE("owner rule with ghosts: a pair is listed only by the owner of its lower gid", "[neighbor][ghost]") {
  LinearContactParams law;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    const double skin = 5.0e-5 * static_cast<double>(seed - 2);
    ParticleStore p = random_packing(2000, seed, 0.6, false);
    // The last 400 slots become ghosts (copies of other ranks' particles).
    p.n_owned = p.size() - 400;
    INFO("seed = " << seed << ", skin = " << skin);
    ContactHistory hist;
    hist.clear(p.n_owned);
    PairList pl;
    build_pair_list(p, skin, law, hist, pl);
    const PairSet got = listed_pairs(p, pl);
    CHECK(got == reference_pairs(p, skin));
    CHECK(got == brute_force_pairs(p, skin));
    // Every listed pair: the first (lower-gid) end is owned.  Count pairs by category to be
    // sure each category exists in the sample and obeys the rule.
    std::map<GlobalId, std::size_t> slot;
    for (std::size_t i = 0; i < p.size(); ++i) slot[p.gid[i]] = i;
    long owned_owned = 0, owned_ghost = 0, bad = 0;
    for (const auto& [a, b] : got) {
      const bool ao = slot[a] < p.n_owned, bo = slot[b] < p.n_owned;
      if (!ao)
        ++bad;
      else if (bo)
        ++owned_owned;
      else
        ++owned_ghost;
    }
    CHECK(bad == 0);
    CHECK(owned_owned > 0);
    CHECK(owned_ghost > 0);
    // Ghost-owned pairs with the ghost holding the lower gid exist geometrically but are
    // the other rank's: none may be listed here.
    long ghost_lower_geom = 0, ghost_lower_listed = 0;
    for (std::size_t gi = p.n_owned; gi < p.size(); ++gi)
      for (std::size_t oi = 0; oi < p.n_owned; ++oi) {
        if (p.gid[gi] >= p.gid[oi]) continue;
        const double cut = p.r[gi] + p.r[oi] + skin;
        if ((p.x[gi] - p.x[oi]).squaredNorm() < cut * cut) {
          ++ghost_lower_geom;
          ghost_lower_listed += std::binary_search(got.begin(), got.end(), std::make_pair(p.gid[gi], p.gid[oi]));
        }
      }
    CHECK(ghost_lower_geom > 0);
    CHECK(ghost_lower_listed == 0);
  }
}
