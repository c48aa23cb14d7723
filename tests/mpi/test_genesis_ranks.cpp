// The genesis lattice in parallel (Container::generate): each rank builds only its share of
// the sites, and 1, 2 and 3 ranks create the same particles, bit for bit (gid, position,
// radius), in a cylinder and in a box, N = (1 - porosity) V / E[V_ball] of them; each rank
// creates about N / P, not N.
#include <catch2/catch.hpp>

#include "sub_comm.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <numbers>
#include <vector>

#include "parallel/comm.hpp"
#include "scenarios/blocks/container.hpp"

using namespace rockdem;

namespace {

struct Made {
  std::vector<std::array<double, 5>> balls;  // gid, x, y, z, r (sorted by gid; root only)
  long most_on_a_rank = 0;
  double scale = 0;
};

Made make(const Comm& c, Container::Shape shape, const Vec3& size, const ParticleSpec& spec) {
  EngineSettings es;
  es.radius_hint = spec.radius_max;
  Engine e(c, es);
  Container box(e, shape, size, 0.0);
  Made m;
  m.scale = box.generate(e, spec, 0.37, 5);
  const ParticleStore& p = e.particles();
  std::vector<double> mine;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    mine.insert(mine.end(), {static_cast<double>(p.gid[i]), p.x[i].x(), p.x[i].y(), p.x[i].z(), p.r[i]});
  m.most_on_a_rank = c.max(static_cast<long>(p.n_owned));
  const std::vector<double> all = gather_to_root(c, mine);
  for (std::size_t k = 0; k + 5 <= all.size(); k += 5)
    m.balls.push_back({all[k], all[k + 1], all[k + 2], all[k + 3], all[k + 4]});
  std::sort(m.balls.begin(), m.balls.end());
  return m;
}

void check_shape(Container::Shape shape, const Vec3& size, double volume) {
  ParticleSpec spec;
  spec.radius_min = 0.5e-3;
  spec.radius_max = 0.83e-3;
  const Comm w = Comm::world();
  const auto out = rockdem_test::on_each_rank_count([&](const Comm& c) { return make(c, shape, size, spec); });
  if (!w.root()) return;
  const Made& one = out.at(1);
  const long n = std::lround(0.63 * volume / spec.mean_volume());
  REQUIRE(static_cast<long>(one.balls.size()) == n);
  for (long g = 0; g < n; ++g) CHECK(one.balls[g][0] == static_cast<double>(g));  // gids 0..N-1
  for (const auto& [k, o] : out) {
    INFO(k << " ranks: " << o.balls.size() << " balls, at most " << o.most_on_a_rank << " on a rank");
    CHECK(o.balls == one.balls);
    CHECK(o.scale == one.scale);
    // An equal share of the sites per rank, and the chosen ones among them at random: N / P
    // within a few standard deviations sqrt(N / P).
    CHECK(static_cast<double>(o.most_on_a_rank) < static_cast<double>(n) / k + 5.0 * std::sqrt(double(n) / k) + 1);
  }
}

}  // namespace

TEST_CASE("genesis lattice: the same particles on 1, 2 and 3 ranks, each rank making its share", "[mpi][pack]") {
  SECTION("cylinder") {
    const double d = 0.012, h = 0.01;
    check_shape(Container::Shape::kCylinder, Vec3(d, d, h), std::numbers::pi * 0.25 * d * d * h);
  }
  SECTION("box") { check_shape(Container::Shape::kBox, Vec3(0.01, 0.008, 0.006), 0.01 * 0.008 * 0.006); }
}
