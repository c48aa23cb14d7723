// Parallel bonds under MPI: the same specimen gets the same bonds, bit for bit, on any rank
// count (strengths are drawn from the pair of global ids, physics.md §6), the bonds survive
// migration unchanged, and the drawn population has the documented statistics (theta_b read
// as the bonded fraction; truncated Gaussian strengths).
//
// Rank-count comparisons run inside one mpiexec by splitting MPI_COMM_WORLD (the SubComm
// pattern of test_engine_mpi.cpp): the first k world ranks build the same packing.
#include <catch2/catch.hpp>

#include "jittered_lattice.hpp"
#include "sub_comm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <numeric>
#include <tuple>
#include <vector>

#include "core/bond_params.hpp"
#include "core/rng.hpp"
#include "parallel/engine.hpp"

using namespace rockdem;

namespace {

using rockdem_test::SubComm;

constexpr int kNSide = 11;
constexpr double kSpacing = 1.3e-3;

EngineSettings bond_settings() {
  EngineSettings s;
  s.contact.use_emod = false;
  // Soft linear springs: the packing's overlaps (up to ~0.1 a) must not move the balls
  // noticeably in the few steps taken (bonds are installed at zero force).
  s.contact.kn = 100.0;
  s.contact.ks = 100.0;
  s.contact.fric = 0.5;
  s.motion.gravity = Vec3::Zero();
  s.dt = 1e-7;
  s.skin = 1e-4;
  s.rebalance_every = 5;
  const double L = kNSide * kSpacing;
  s.domain = Box{Vec3::Constant(-1e-3), Vec3::Constant(L + 1e-3)};
  return s;
}

// The shared jittered lattice (jittered_lattice.hpp); particles start at rest.
void fill_lattice(Engine& e) {
  rockdem_test::for_each_lattice_site(e.comm(), kNSide, kSpacing, [&](long g, const Vec3& x, double r, int) {
    e.particles().add_owned(g, x, r, 2650.0);
  });
}

BondParams study_params() {
  BondParams b;  // Table 2: ten 8.32 MPa, coh 16.64 MPa, R_sd 0.42, theta_b 0.7 (bonded fraction)
  b.seed = 20240607;
  return b;
}

// One bond: (gid_a, gid_b, ten, coh, radius, kn, ks); gids are exact in a double (< 2^53).
using Rec = std::array<double, 7>;

// Every intact bond on the communicator, gathered on its rank 0 and sorted by gid pair.
std::vector<Rec> gather_bonds(const Engine& e) {
  const Comm& c = e.comm();
  const auto& p = e.particles();
  const auto& pl = e.pairs();
  std::vector<double> mine;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) {
      if (pl.bond.empty() || pl.bond[k] < 0) continue;
      const BondState& b = pl.bonds[pl.bond[k]];
      const Rec r = {
          static_cast<double>(p.gid[i]), static_cast<double>(p.gid[pl.j[k]]), b.ten, b.coh, b.radius, b.kn, b.ks};
      mine.insert(mine.end(), r.begin(), r.end());
    }
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(c.size), displs(c.size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, c.comm);
  std::vector<double> all;
  if (c.root()) {
    std::exclusive_scan(counts.begin(), counts.end(), displs.begin(), 0);
    all.resize(static_cast<std::size_t>(displs.back() + counts.back()));
  }
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, c.comm);
  std::vector<Rec> out(all.size() / 7);
  for (std::size_t q = 0; q < out.size(); ++q) std::copy_n(all.begin() + 7 * q, 7, out[q].begin());
  std::sort(out.begin(), out.end(),
            [](const Rec& x, const Rec& y) { return std::tie(x[0], x[1]) < std::tie(y[0], y[1]); });
  return out;
}

// Listed ball-ball pairs with gap <= `gap` (eligible for bonding), summed over ranks.
long eligible_pairs(const Engine& e, double gap) {
  const auto& p = e.particles();
  const auto& pl = e.pairs();
  long n = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k) {
      const std::uint32_t j = pl.j[k];
      n += ((p.x[j] - p.x[i]).norm() - p.r[i] - p.r[j] <= gap);
    }
  return e.comm().sum(n);
}

bool bitwise_equal(const std::vector<Rec>& x, const std::vector<Rec>& y) {
  return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(Rec)) == 0);
}

// Moments of the standard normal truncated below at z0 (resampling keeps the shape above
// z0): mean lambda and variance 1 + z0 lambda - lambda^2, lambda = phi(z0) / (1 - Phi(z0)).
void truncated_normal(double z0, double& mean, double& var) {
  const double phi = std::exp(-0.5 * z0 * z0) / std::sqrt(2 * std::numbers::pi);
  const double tail = 0.5 * std::erfc(z0 / std::sqrt(2.0));
  const double lambda = phi / tail;
  mean = lambda;
  var = 1 + z0 * lambda - lambda * lambda;
}

struct Sample {
  double n = 0, mean = 0, sd = 0, se_mean = 0, se_sd = 0, min = 0;
};
// Sample mean and standard deviation with their standard errors: se(mean) = s / sqrt(n);
// se(s) = se(s^2) / (2 s) with se(s^2) = sqrt((m4 - s^4) / n) (any distribution, large n).
Sample sample(const std::vector<double>& v) {
  Sample s;
  s.n = static_cast<double>(v.size());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / s.n;
  double m2 = 0, m4 = 0;
  for (double x : v) {
    const double d = x - s.mean;
    m2 += d * d;
    m4 += d * d * d * d;
  }
  m2 /= s.n;
  m4 /= s.n;
  s.sd = std::sqrt(m2 * s.n / (s.n - 1));
  s.se_mean = s.sd / std::sqrt(s.n);
  s.se_sd = std::sqrt((m4 - m2 * m2) / s.n) / (2 * s.sd);
  s.min = *std::min_element(v.begin(), v.end());
  return s;
}

// Mean and sd of strengths drawn by `p` for a mean strength `mean`.
void expected_strength(const BondParams& p, double mean, double& mu, double& sd) {
  double zm, zv;
  truncated_normal((p.strength_floor - 1.0) / p.rsd, zm, zv);
  mu = mean * (1 + p.rsd * zm);
  sd = mean * p.rsd * std::sqrt(zv);
}

}  // namespace

TEST_CASE("bonds and their strengths are identical on 1 rank and on all ranks, and survive migration", "[mpi][bond]") {
  const Comm w = Comm::world();
  const BondParams bp = study_params();
  std::map<int, std::vector<Rec>> sets, after_move;
  std::map<int, long> counts, eligible;
  std::vector<int> ranks = {1};
  if (w.size > 2) ranks.push_back(2);
  if (w.size > 1) ranks.push_back(w.size);
  for (int k : ranks) {
    SubComm sc(k);
    if (!sc.active) continue;
    Engine e(sc.comm, bond_settings());
    fill_lattice(e);
    e.initialize();
    eligible[k] = eligible_pairs(e, bp.gap);
    counts[k] = e.install_bonds(bp);
    sets[k] = gather_bonds(e);
    // Carry every particle across the box (most change owner) and rebuild; with a rebalance
    // threshold of 1 every rebuild also repartitions with METIS (rank count > 1). The bond
    // records must travel with the particle histories.
    e.set_rebalance(1, 1.0);
    for (int round = 0; round < 4; ++round) {
      for (std::size_t i = 0; i < e.particles().n_owned; ++i)
        e.particles().x[i].x() += 0.3 * kNSide * kSpacing * (round % 2 ? -1 : 1);
      e.request_rebuild();
      e.step();
    }
    if (k > 1) CHECK(e.counters().migrated > 0);
    CHECK(e.stats().bonds == counts[k]);
    after_move[k] = gather_bonds(e);
  }
  if (!w.root()) return;
  const std::vector<Rec>& ref = sets.at(1);
  REQUIRE(counts.at(1) > 500);
  CHECK(static_cast<long>(ref.size()) == counts.at(1));
  for (int k : ranks) {
    CAPTURE(k);
    CHECK(counts.at(k) == counts.at(1));
    CHECK(eligible.at(k) == eligible.at(1));
    CHECK(bitwise_equal(sets.at(k), ref));
    // The static fields (gids, strengths, radius, stiffness) are untouched by migration.
    CHECK(bitwise_equal(after_move.at(k), ref));
  }
}

TEST_CASE("bonds survive an explicit Engine::repartition() between steps", "[mpi][bond]") {
  // Regression for a fixed bug (Engine::repartition now extracts the live history first); before: called between steps (public API),
  // it migrates particles with the stale hist_ (extracted at the previous rebuild, before
  // install_bonds, so without bonds) and leaves lists_valid_ = true; the next rebuild then
  // extracts history from pair lists that index the pre-migration particle arrays. When the
  // owned count changed, extract_history finds the list size mismatched and drops all
  // history: every bond (and every linear shear force) is lost (0 of ~1550 bonds at 2 and 3
  // ranks); when the count happens to be unchanged the histories are attached to the wrong
  // particles. (Inside rebuild() the call is safe: the extraction has just happened.)
  // Fix: at the start of repartition(), `if (lists_valid_) { extract_history(p_, pairs_,
  // wpairs_, hist_); lists_valid_ = false; }`, and set lists_valid_ = false in rebuild()
  // right after its own extraction so the nested call does not extract again.
  const BondParams bp = study_params();
  Engine e(Comm::world(), bond_settings());
  fill_lattice(e);
  e.initialize();
  const long n = e.install_bonds(bp);
  const std::vector<Rec> before = gather_bonds(e);
  e.step();
  for (int round = 0; round < 2; ++round) {
    // Move the particles so that the new METIS partition differs, then repartition.
    for (std::size_t i = 0; i < e.particles().n_owned; ++i)
      e.particles().x[i].x() += 0.3 * kNSide * kSpacing * (round ? -1 : 1);
    e.request_rebuild();
    e.step();
    e.repartition();
    e.step();
    CHECK(e.stats().bonds == n);
  }
  const std::vector<Rec> after = gather_bonds(e);
  if (e.comm().root()) CHECK(bitwise_equal(after, before));
}

TEST_CASE("bonded fraction theta_b and strength statistics on a packing", "[mpi][bond]") {
  const BondParams bp = study_params();
  Engine e(Comm::world(), bond_settings());
  fill_lattice(e);
  e.initialize();
  const long n_elig = eligible_pairs(e, bp.gap);
  const long n_bond = e.install_bonds(bp);
  const std::vector<Rec> recs = gather_bonds(e);
  if (!e.comm().root()) return;
  REQUIRE(n_elig > 1000);
  // Bonded fraction: binomial(n_elig, theta); 3 standard deviations.
  const double theta = bp.theta;
  const double frac = static_cast<double>(n_bond) / n_elig;
  const double sd_frac = std::sqrt(theta * (1 - theta) / n_elig);
  INFO("eligible " << n_elig << ", bonded " << n_bond << ", fraction " << frac << " +- " << sd_frac);
  CHECK(std::abs(frac - theta) <= 3 * sd_frac);
  // Strengths: sample mean and sd against the truncated normal (resampled below
  // floor x mean), within 3.5 standard errors each (4 checks: a false alarm rate ~2e-3).
  for (int field : {2, 3}) {
    const double mean = field == 2 ? bp.ten : bp.coh;
    std::vector<double> v;
    for (const Rec& r : recs) v.push_back(r[field]);
    const Sample s = sample(v);
    double mu, sd;
    expected_strength(bp, mean, mu, sd);
    CAPTURE(field, s.n, s.mean, mu, s.se_mean, s.sd, sd, s.se_sd, s.min);
    CHECK(std::abs(s.mean - mu) <= 3.5 * s.se_mean);
    CHECK(std::abs(s.sd - sd) <= 3.5 * s.se_sd);
    CHECK(s.min > bp.strength_floor * mean);
  }
}

TEST_CASE("strength draws: truncated Gaussian, independent or correlated, on a large synthetic sample", "[mpi][bond]") {
  // 2e5 synthetic pairs: standard errors ~0.1 % of the mean, so the +1.0 % shift of the mean
  // caused by the truncation at 1e-3 x mean (R_sd = 0.42: 0.87 % of the Gaussian lies below)
  // is resolved (~8 standard errors) and checked.
  BondParams bp = study_params();
  const int n = 200000;
  std::vector<double> ten, coh;
  long selected = 0;
  ten.reserve(n);
  coh.reserve(n);
  for (int q = 0; q < n; ++q) {
    const std::int64_t a = 3 * q, b = 3 * q + 1 + (q % 7);
    selected += pair_selected(bp, a, b);
    const BondState s = make_bond(bp, a, b, 6e-4, 5e-4);
    ten.push_back(s.ten);
    coh.push_back(s.coh);
    if (q < 100) {
      // Symmetric in the pair, and the geometry of the deformability method.
      const BondState t = make_bond(bp, b, a, 5e-4, 6e-4);
      CHECK(t.ten == s.ten);
      CHECK(t.coh == s.coh);
      CHECK(s.radius == Approx(5e-4).epsilon(1e-15));
      CHECK(s.kn == Approx(bp.emod / 1.1e-3).epsilon(1e-14));
    }
  }
  const double sd_frac = std::sqrt(bp.theta * (1 - bp.theta) / n);
  CHECK(std::abs(static_cast<double>(selected) / n - bp.theta) <= 3 * sd_frac);
  double mu_t, sd_t, mu_c, sd_c;
  expected_strength(bp, bp.ten, mu_t, sd_t);
  expected_strength(bp, bp.coh, mu_c, sd_c);
  const Sample st = sample(ten), sc = sample(coh);
  CAPTURE(st.mean, mu_t, st.se_mean, st.sd, sd_t, st.se_sd, sc.mean, mu_c, sc.sd, sd_c);
  CHECK(std::abs(st.mean - mu_t) <= 3.5 * st.se_mean);
  CHECK(std::abs(st.sd - sd_t) <= 3.5 * st.se_sd);
  CHECK(std::abs(sc.mean - mu_c) <= 3.5 * sc.se_mean);
  CHECK(std::abs(sc.sd - sd_c) <= 3.5 * sc.se_sd);
  // The untruncated mean is rejected: the test sees the truncation.
  CHECK(std::abs(st.mean - bp.ten) > 3.5 * st.se_mean);
  CHECK(st.min > bp.strength_floor * bp.ten);
  CHECK(sc.min > bp.strength_floor * bp.coh);
  // Independent draws (default): sample correlation within 4 / sqrt(n) of 0.
  double cov = 0;
  for (int q = 0; q < n; ++q) cov += (ten[q] - st.mean) * (coh[q] - sc.mean);
  const double rho = cov / n / (st.sd * sc.sd);
  CHECK(std::abs(rho) <= 4.0 / std::sqrt(static_cast<double>(n)));
  // Correlated draws: cohesion is the same quantile, coh / ten = coh_mean / ten_mean.
  bp.correlated = true;
  for (int q = 0; q < 1000; ++q) {
    const BondState s = make_bond(bp, 5 * q, 5 * q + 2, 5e-4, 5e-4);
    CHECK(s.coh / s.ten == Approx(bp.coh / bp.ten).epsilon(1e-14));
  }
  // rsd = 0: exactly the means.
  bp.rsd = 0.0;
  const BondState s0 = make_bond(bp, 1, 2, 5e-4, 5e-4);
  CHECK(s0.ten == bp.ten);
  CHECK(s0.coh == bp.coh);
}
