// The contact-force fabric over ranks (scenarios/blocks/fabric_report.hpp): a jittered cubic
// lattice whose touching neighbours lie along the axes, after one step of its initial
// overlaps' forces. Its compressive contacts point along x, y and z within the jitter (angles
// under ~4 degrees), so in every plane the rose's weight lies in the bins at 0 and 90 degrees
// (folded: 0-10, 80-100 and 170-180) but for the faint projections of the contacts normal to
// the plane, the tensor's off-diagonal terms are a few percent of the
// diagonal; and 1, 2 and 3 ranks count the same contacts with the same sums (to round-off: the
// same particles, forces summed in another order).
#include <catch2/catch.hpp>

#include "jittered_lattice.hpp"
#include "sub_comm.hpp"

#include <limits>
#include <map>
#include <vector>

#include "parallel/engine.hpp"
#include "scenarios/blocks/fabric_report.hpp"

using namespace rockdem;

namespace {

constexpr int kNSide = 7;
constexpr double kSpacing = 1.0e-3;

std::vector<double> lattice_fabric(const Comm& c) {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 1e4;
  s.contact.ks = 1e4;
  s.skin = 1e-4;
  const double L = kNSide * kSpacing;
  s.domain = Box{Vec3::Constant(-1e-3), Vec3::Constant(L + 1e-3)};
  Engine e(c, s);
  rockdem_test::for_each_lattice_site(c, kNSide, kSpacing,
                                      [&](long g, Vec3 x, double r, int) { e.particles().add_owned(g, x, r, 2650.0); });
  e.initialize();
  e.run(1);
  const double inf = std::numeric_limits<double>::infinity();
  // The lower half in x: a region boundary that cuts through the lattice.
  const ContactFabric f = global_contact_fabric(e, Vec3(-inf, -inf, -inf), Vec3(0.5 * L, inf, inf));
  return f.sums();
}

}  // namespace

TEST_CASE("contact fabric of an axis-aligned lattice, the same on 1, 2 and 3 ranks", "[mpi][fabric]") {
  const Comm w = Comm::world();
  const auto out = rockdem_test::on_each_rank_count([&](const Comm& c) { return lattice_fabric(c); });
  if (!w.root()) return;
  ContactFabric one;
  one.sums() = out.at(1);
  INFO("1 rank: " << one.compressive() << " compressive contacts, mean force " << one.mean_force() << " N");
  REQUIRE(one.compressive() > 100);
  const Eigen::Matrix3d t = one.tensor();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) CHECK(std::abs(t(a, b)) < 0.05 * t(a, a));
  for (FabricPlane p : {FabricPlane::kXZ, FabricPlane::kYZ, FabricPlane::kXY}) {
    double all = 0.0, axes = 0.0;
    for (int b = 0; b < one.bins(); ++b) {
      all += one.rose_weight(p, b);
      if (b == 0 || b == 8 || b == 9 || b == one.bins() - 1) axes += one.rose_weight(p, b);
    }
    // The rest is the projections of the contacts normal to the plane, weighted f sin^2(delta)
    // with delta their jitter angle (< ~4 degrees): under 0.5 % of their force.
    CHECK(axes > 0.99 * all);
  }
  for (const auto& [k, sums] : out) {
    ContactFabric o;
    o.sums() = sums;
    INFO(k << " ranks: " << o.compressive() << " compressive contacts");
    CHECK(o.compressive() == one.compressive());
    CHECK(o.tensile() == one.tensile());
    CHECK(o.force_sum() == Approx(one.force_sum()).epsilon(1e-12));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) CHECK(o.tensor()(a, b) == Approx(t(a, b)).epsilon(1e-10).margin(1e-14));
  }
}
