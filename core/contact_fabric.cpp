#include "core/contact_fabric.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace rockdem {

namespace {
// Layout of the sums: [compressive count, tensile count, force sum, 6 tensor components
// (xx yy zz xy xz yz) of sum f n n^T], then per plane the bins' weights, then their counts.
constexpr std::size_t kHead = 9;
constexpr int kPlanes = 3;
// The plane's two axes (first, second): the angle runs from the first towards the second.
constexpr int kAxes[kPlanes][2] = {{0, 2}, {1, 2}, {0, 1}};
}  // namespace

const char* fabric_plane_name(FabricPlane p) {
  switch (p) {
    case FabricPlane::kXZ: return "xz";
    case FabricPlane::kYZ: return "yz";
    case FabricPlane::kXY: return "xy";
  }
  return "?";
}

ContactFabric::ContactFabric(int bins) : bins_(bins) {
  if (bins < 1) throw std::invalid_argument("ContactFabric: bins must be >= 1");
  s_.assign(kHead + 2 * kPlanes * static_cast<std::size_t>(bins), 0.0);
}

std::size_t ContactFabric::rose_index(FabricPlane p, int b) const {
  return kHead + static_cast<std::size_t>(static_cast<int>(p) * bins_ + b);
}

void ContactFabric::add(const Vec3& n_in, double f) {
  const double len = n_in.norm();
  if (!(len > 0.0) || f == 0.0) return;
  if (f < 0.0) {
    s_[1] += 1.0;
    return;
  }
  const Vec3 n = n_in / len;
  s_[0] += 1.0;
  s_[2] += f;
  s_[3] += f * n.x() * n.x();
  s_[4] += f * n.y() * n.y();
  s_[5] += f * n.z() * n.z();
  s_[6] += f * n.x() * n.y();
  s_[7] += f * n.x() * n.z();
  s_[8] += f * n.y() * n.z();
  const std::size_t counts = static_cast<std::size_t>(kPlanes * bins_);
  for (int p = 0; p < kPlanes; ++p) {
    const double a = n[kAxes[p][0]], b = n[kAxes[p][1]];
    const double proj2 = a * a + b * b;
    if (proj2 <= 0.0) continue;
    double deg = std::atan2(b, a) * 180.0 / std::numbers::pi;  // (-180, 180]
    if (deg < 0.0) deg += 180.0;
    if (deg >= 180.0) deg -= 180.0;
    const int bin = std::min(bins_ - 1, static_cast<int>(deg / bin_width_deg()));
    const std::size_t k = rose_index(static_cast<FabricPlane>(p), bin);
    s_[k] += f * proj2;
    s_[k + counts] += 1.0;
  }
}

long ContactFabric::compressive() const { return std::lround(s_[0]); }
long ContactFabric::tensile() const { return std::lround(s_[1]); }
double ContactFabric::force_sum() const { return s_[2]; }
double ContactFabric::mean_force() const { return s_[0] > 0.0 ? s_[2] / s_[0] : 0.0; }

Eigen::Matrix3d ContactFabric::tensor() const {
  Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
  if (!(s_[2] > 0.0)) return t;
  t << s_[3], s_[6], s_[7], s_[6], s_[4], s_[8], s_[7], s_[8], s_[5];
  return t / s_[2];
}

std::array<double, 3> ContactFabric::principal() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(tensor());
  const Vec3 ev = es.eigenvalues();  // ascending
  return {ev[2], ev[1], ev[0]};
}

Vec3 ContactFabric::major_direction() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(tensor());
  Vec3 d = es.eigenvectors().col(2);
  if (d.z() < 0.0) d = -d;
  return d;
}

double ContactFabric::anisotropy() const {
  const auto f = principal();
  return f[0] - f[2];
}

double ContactFabric::rose_weight(FabricPlane p, int b) const { return s_[rose_index(p, b)]; }
long ContactFabric::rose_count(FabricPlane p, int b) const {
  return std::lround(s_[rose_index(p, b) + static_cast<std::size_t>(kPlanes * bins_)]);
}

void add_pair_contacts(ContactFabric& f, const ParticleStore& p, const PairList& pairs, const Vec3& lo,
                       const Vec3& hi) {
  const bool bonded = pairs.bond.size() == pairs.state.size();
  for (std::size_t i = 0; i + 1 < pairs.offset.size(); ++i)
    for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
      const bool bond = bonded && pairs.bond[k] >= 0;
      if (!bond && pairs.state[k].fn == 0.0) continue;  // neither touching nor bonded
      const std::uint32_t j = pairs.j[k];
      const Vec3 mid = 0.5 * (p.x[i] + p.x[j]);
      if ((mid.array() < lo.array()).any() || (mid.array() > hi.array()).any()) continue;
      const double fn = pairs.state[k].fn + (bond ? pairs.bonds[pairs.bond[k]].fn : 0.0);
      f.add(p.x[j] - p.x[i], fn);
    }
}

}  // namespace rockdem
