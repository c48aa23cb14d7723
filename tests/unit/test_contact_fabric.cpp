// Contact-force fabric (core/contact_fabric.hpp): the tensor and the roses of known contact
// sets, against their closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "core/contact_fabric.hpp"

using namespace rockdem;

namespace {
double deg(double d) { return d * std::numbers::pi / 180.0; }
double plane_total(const ContactFabric& f, FabricPlane p) {
  double s = 0.0;
  for (int b = 0; b < f.bins(); ++b) s += f.rose_weight(p, b);
  return s;
}
}  // namespace

TEST_CASE("fabric: contacts along z give a uniaxial tensor and the 90 degree bins", "[fabric]") {
  ContactFabric f;
  for (int k = 0; k < 10; ++k) f.add(Vec3(0, 0, k % 2 ? 1.0 : -3.0), 2.0);  // any length, either sign
  CHECK(f.compressive() == 10);
  CHECK(f.force_sum() == Approx(20.0));
  const auto p = f.principal();
  CHECK(p[0] == Approx(1.0).epsilon(1e-14));
  CHECK(std::abs(p[1]) < 1e-14);
  CHECK(std::abs(p[2]) < 1e-14);
  CHECK(f.anisotropy() == Approx(1.0).epsilon(1e-14));
  CHECK(f.major_direction().z() == Approx(1.0).epsilon(1e-14));
  // 90 deg opens bin 9 of 18 ([90, 100)) in the two vertical planes; nothing in the horizontal.
  CHECK(f.rose_weight(FabricPlane::kXZ, 9) == Approx(20.0));
  CHECK(f.rose_count(FabricPlane::kYZ, 9) == 10);
  CHECK(plane_total(f, FabricPlane::kXY) == 0.0);
}

TEST_CASE("fabric: an oblique contact splits its weight f |n_p|^2 over the planes", "[fabric]") {
  ContactFabric f;
  const Vec3 n(std::cos(deg(35)), 0.0, std::sin(deg(35)));
  f.add(n, 4.0);
  f.add(-n, 4.0);  // the same contact seen from its other ball: the same bins
  // xz: at 35 deg (bin 3) with all of it; yz: the projection (0, sin) at 90 deg; xy: (cos, 0) at 0.
  CHECK(f.rose_weight(FabricPlane::kXZ, 3) == Approx(8.0));
  CHECK(f.rose_weight(FabricPlane::kYZ, 9) == Approx(8.0 * std::pow(std::sin(deg(35)), 2)));
  CHECK(f.rose_weight(FabricPlane::kXY, 0) == Approx(8.0 * std::pow(std::cos(deg(35)), 2)));
  // Each component of n n^T appears in two planes: the roses together hold 2 sum f.
  const double all = plane_total(f, FabricPlane::kXZ) + plane_total(f, FabricPlane::kYZ) +
                     plane_total(f, FabricPlane::kXY);
  CHECK(all == Approx(2.0 * f.force_sum()).epsilon(1e-14));
  CHECK(f.tensor()(0, 2) == Approx(std::cos(deg(35)) * std::sin(deg(35))).epsilon(1e-14));
  CHECK(f.major_direction().dot(n) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("fabric: tension is counted apart and zero forces are ignored", "[fabric]") {
  ContactFabric f;
  f.add(Vec3(1, 0, 0), -5.0);
  f.add(Vec3(1, 0, 0), 0.0);
  f.add(Vec3::Zero(), 3.0);
  CHECK(f.tensile() == 1);
  CHECK(f.compressive() == 0);
  CHECK(f.tensor().isZero());
  CHECK(f.mean_force() == 0.0);
}

TEST_CASE("fabric: isotropic normals give F = I/3 and flat roses", "[fabric]") {
  // 200,000 directions uniform on the sphere (normalised Gaussians), unit forces. The sampling
  // error of a diagonal component is sd(n_z^2) / sqrt(N) = 0.30 / 447 = 7e-4, so 5e-3 is seven
  // standard errors; a rose bin holds ~11,000 contacts, the relative sd of its weight is
  // ~0.45 / 105 = 0.4 %, so 3 % is seven.
  std::mt19937_64 g(2026);
  std::normal_distribution<double> n01;
  ContactFabric f;
  const long n = 200000;
  for (long k = 0; k < n; ++k) f.add(Vec3(n01(g), n01(g), n01(g)), 1.0);
  for (double v : f.principal()) CHECK(v == Approx(1.0 / 3.0).margin(5e-3));
  CHECK(f.anisotropy() < 1e-2);
  // Each plane holds E|n_p|^2 = 2/3 of the weight, evenly over its bins.
  for (FabricPlane p : {FabricPlane::kXZ, FabricPlane::kYZ, FabricPlane::kXY})
    for (int b = 0; b < f.bins(); ++b) CHECK(f.rose_weight(p, b) == Approx(n * (2.0 / 3.0) / f.bins()).epsilon(0.03));
}

TEST_CASE("fabric: pair contacts inside the region, with linear and bond parts", "[fabric]") {
  ParticleStore p;
  p.x = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(5, 0, 0)};
  p.n_owned = 4;
  PairList pl;
  // 0-1 touching (linear 5 N), 0-2 bonded (linear 1 N + bond 2 N), 2-3 touching but outside.
  pl.offset = {0, 2, 2, 3, 3};
  pl.j = {1, 2, 3};
  pl.state.resize(3);
  pl.state[0].fn = 5.0;
  pl.state[1].fn = 1.0;
  pl.state[2].fn = 7.0;
  pl.bond = {-1, 0, -1};
  pl.bonds.resize(1);
  pl.bonds[0].fn = 2.0;
  ContactFabric f;
  add_pair_contacts(f, p, pl, Vec3(-1, -1, -1), Vec3(2, 1, 2));
  CHECK(f.compressive() == 2);
  CHECK(f.force_sum() == Approx(8.0));
  CHECK(f.tensor()(0, 0) == Approx(5.0 / 8.0));
  CHECK(f.tensor()(2, 2) == Approx(3.0 / 8.0));
}
