#include "scenarios/blocks/container.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "core/rng.hpp"
#include "scenarios/blocks/genesis_lattice.hpp"

namespace rockdem {

namespace {
PlaneWall& plane(Engine& e, int w) { return std::get<PlaneWall>(e.walls()[w].shape); }
const PlaneWall& plane(const Engine& e, int w) { return std::get<PlaneWall>(e.walls()[w].shape); }
}  // namespace

Container::Container(Engine& e, Shape shape, const Vec3& size, double wall_fric) : shape_(shape), size_(size) {
  auto& walls = e.walls();
  auto add = [&](const char* name, WallShape s) {
    walls.push_back(Wall::make(name, std::move(s), wall_fric));
    return static_cast<int>(walls.size()) - 1;
  };
  bottom_ = add("bottom", PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()});
  top_ = add("top", PlaneWall{Vec3(0, 0, size.z()), -Vec3::UnitZ(), Vec3::Zero()});
  if (shape == Shape::kCylinder) {
    lateral_.push_back(add("side", CylinderWall{Vec3::Zero(), Vec3::UnitZ(), 0.5 * size.x(), 0.0}));
  } else {
    lateral_.push_back(add("xlo", PlaneWall{Vec3(-0.5 * size.x(), 0, 0), Vec3::UnitX(), Vec3::Zero()}));
    lateral_.push_back(add("xhi", PlaneWall{Vec3(0.5 * size.x(), 0, 0), -Vec3::UnitX(), Vec3::Zero()}));
    lateral_.push_back(add("ylo", PlaneWall{Vec3(0, -0.5 * size.y(), 0), Vec3::UnitY(), Vec3::Zero()}));
    lateral_.push_back(add("yhi", PlaneWall{Vec3(0, 0.5 * size.y(), 0), -Vec3::UnitY(), Vec3::Zero()}));
  }
}

Box Container::bounding_box(double margin) const {
  Box b;
  b.lo = Vec3(-0.5 * size_.x() - margin, -0.5 * size_.y() - margin, -margin);
  b.hi = Vec3(0.5 * size_.x() + margin, 0.5 * size_.y() + margin, size_.z() + margin);
  return b;
}

ContainerState Container::measure(const Engine& e, double ball_volume) const {
  ContainerState s;
  const auto& walls = e.walls();
  s.height = plane(e, top_).point.z() - plane(e, bottom_).point.z();
  double end_area = 0.0;
  if (shape_ == Shape::kCylinder) {
    const double r = std::get<CylinderWall>(walls[lateral_[0]].shape).radius;
    end_area = std::numbers::pi * r * r;
    s.width = 2.0 * r;
    s.sigma_lateral = walls[lateral_[0]].normal_force / (2.0 * std::numbers::pi * r * s.height);
  } else {
    const double lx = plane(e, lateral_[1]).point.x() - plane(e, lateral_[0]).point.x();
    const double ly = plane(e, lateral_[3]).point.y() - plane(e, lateral_[2]).point.y();
    end_area = lx * ly;
    s.width = 0.5 * (lx + ly);
    s.sigma_lateral = (walls[lateral_[0]].normal_force + walls[lateral_[1]].normal_force) / (4.0 * ly * s.height) +
                      (walls[lateral_[2]].normal_force + walls[lateral_[3]].normal_force) / (4.0 * lx * s.height);
  }
  s.volume = end_area * s.height;
  s.sigma_top = walls[top_].normal_force / end_area;
  s.sigma_bottom = walls[bottom_].normal_force / end_area;
  s.porosity = 1.0 - ball_volume / s.volume;
  return s;
}

namespace {
// Positive servo velocity moves the wall away from the specimen, i.e. against its normal.
void drive_plane(Engine& e, int w, double sigma, double area, const ServoParams& sp) {
  const double v = servo_velocity(sp, sigma, area, e.walls()[w].stiffness_sum, e.dt());
  plane(e, w).velocity = -v * plane(e, w).normal;
}
}  // namespace

void Container::servo(Engine& e, const ContainerState& s, const ServoParams& lateral, const ServoParams& axial) const {
  const double end_area = s.volume / s.height;
  drive_plane(e, top_, s.sigma_top, end_area, axial);
  drive_plane(e, bottom_, s.sigma_bottom, end_area, axial);
  servo_lateral(e, s, lateral);
}

void Container::servo_lateral(Engine& e, const ContainerState& s, const ServoParams& lateral) const {
  auto& walls = e.walls();
  const double dt = e.dt();
  if (shape_ == Shape::kCylinder) {
    const double r = 0.5 * s.width;
    auto& cyl = std::get<CylinderWall>(walls[lateral_[0]].shape);
    cyl.radial_velocity = servo_velocity(lateral, s.sigma_lateral, 2.0 * std::numbers::pi * r * s.height,
                                         walls[lateral_[0]].stiffness_sum, dt);
  } else {
    const double lx = plane(e, lateral_[1]).point.x() - plane(e, lateral_[0]).point.x();
    const double ly = plane(e, lateral_[3]).point.y() - plane(e, lateral_[2]).point.y();
    for (int k = 0; k < 4; ++k) {
      const int w = lateral_[k];
      const double area = (k < 2 ? ly : lx) * s.height;
      drive_plane(e, w, walls[w].normal_force / area, area, lateral);
    }
  }
}

StepHook Container::servo_hook(const ServoParams& lateral, const ServoParams& axial) const {
  // Volume-free quantities only: the ball volume is not needed to servo.
  return [this, lateral, axial](Engine& e) { servo(e, measure(e, 1.0), lateral, axial); };
}

StepHook Container::lateral_servo_hook(const ServoParams& lateral) const {
  return [this, lateral](Engine& e) { servo_lateral(e, measure(e, 1.0), lateral); };
}

void Container::remove_lateral(Engine& e) const {
  for (int w : lateral_) {
    std::visit(
        [&](auto& sh) {
          if constexpr (std::is_same_v<std::decay_t<decltype(sh)>, PlaneWall>) {
            sh.point -= 10.0 * size_.maxCoeff() * sh.normal;
            sh.velocity = Vec3::Zero();
          } else if constexpr (std::is_same_v<std::decay_t<decltype(sh)>, CylinderWall>) {
            sh.radius += 10.0 * size_.maxCoeff();
            sh.radial_velocity = 0.0;
          }
        },
        e.walls()[w].shape);
  }
  e.request_rebuild();
}

void Container::stop(Engine& e) const {
  for (Wall& w : e.walls())
    std::visit(
        [](auto& sh) {
          using T = std::decay_t<decltype(sh)>;
          if constexpr (std::is_same_v<T, PlaneWall>) {
            sh.velocity = Vec3::Zero();
          } else if constexpr (std::is_same_v<T, MeshWall>) {
            sh.velocity = Vec3::Zero();
            sh.angular_velocity = Vec3::Zero();
          } else {
            sh.radial_velocity = 0.0;
          }
        },
        w.shape);
}

bool Container::inside(const Vec3& x, double m) const {
  if (x.z() < m || x.z() > size_.z() - m) return false;
  if (shape_ == Shape::kCylinder) return std::hypot(x.x(), x.y()) <= 0.5 * size_.x() - m;
  return std::abs(x.x()) <= 0.5 * size_.x() - m && std::abs(x.y()) <= 0.5 * size_.y() - m;
}

namespace {

// The n-th smallest (hash, site) pair over all ranks, as a selection: each rank holds the hashes
// of the sites [first, first + h.size()) (the ranks' ranges ascending with the rank), and gets
// back which of its sites are among the n smallest pairs (hash first, then the site index, as
// std::nth_element on the pairs would order them). A bisection on the 64-bit hash value: 64
// collective counts, no rank ever holds another's hashes. Collective.
std::vector<bool> smallest_sites(const Comm& c, const std::vector<std::uint64_t>& h, long n) {
  auto count_at_most = [&](std::uint64_t t) {
    long k = 0;
    for (std::uint64_t v : h) k += v <= t;
    return c.sum(k);
  };
  std::uint64_t lo = 0, hi = ~std::uint64_t{0};  // the threshold T: the smallest with count(<= T) >= n
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (count_at_most(mid) >= n)
      hi = mid;
    else
      lo = mid + 1;
  }
  const std::uint64_t t = lo;
  long less = 0, equal = 0;
  for (std::uint64_t v : h) less += v < t, equal += v == t;
  // Ties at T go to the lowest sites: the ranks below take theirs first.
  const long need = n - c.sum(less);
  const long below = c.exscan(equal);
  std::vector<bool> pick(h.size());
  long seen = below;
  for (std::size_t s = 0; s < h.size(); ++s) pick[s] = h[s] < t || (h[s] == t && seen++ < need);
  return pick;
}

}  // namespace

double Container::generate(Engine& e, const ParticleSpec& spec, double porosity, std::uint64_t seed) const {
  const double volume = (shape_ == Shape::kCylinder ? std::numbers::pi * 0.25 * size_.x() * size_.x()
                                                    : size_.x() * size_.y()) *
                        size_.z();
  const long n_target = std::lround((1.0 - porosity) * volume / spec.mean_volume());
  if (n_target < 1) throw std::runtime_error("the container is too small for one particle");
  // Lattice spacing: shrink until enough sites lie inside, half a spacing from every wall.
  double a = std::cbrt(volume / static_cast<double>(n_target));
  std::optional<GenesisLattice> lattice;
  for (int iter = 0; iter < 400 && (!lattice || lattice->sites() < n_target); ++iter, a *= 0.99) {
    const double m = 0.5 * a;
    const Vec3 lo(-0.5 * size_.x() + m, -0.5 * size_.y() + m, m);
    const int nx = static_cast<int>(std::floor((size_.x() - 2 * m) / a)) + 1;
    const int ny = static_cast<int>(std::floor((size_.y() - 2 * m) / a)) + 1;
    const int nz = static_cast<int>(std::floor((size_.z() - 2 * m) / a)) + 1;
    lattice.emplace(a, lo, nx, ny, nz, [&](const Vec3& x) { return inside(x, m * 0.999); });
  }
  if (!lattice || lattice->sites() < n_target) throw std::runtime_error("could not place the particles");
  // (a has been shrunk once more past the lattice's: the radii and jitter below use that.)
  // Each rank holds an equal range of the sites and chooses its own among the n_target with the
  // smallest hashes; a chosen site's gid is its rank among the chosen in site order.
  const Comm& c = e.comm();
  const long sites = lattice->sites();
  const long first = sites * c.rank / c.size, last = sites * (c.rank + 1) / c.size;
  std::vector<std::uint64_t> hash(static_cast<std::size_t>(last - first));
  for (long s = first; s < last; ++s) hash[s - first] = rng::bits(seed, static_cast<std::uint64_t>(s), 7);
  const std::vector<bool> pick = smallest_sites(c, hash, n_target);
  long mine = 0;
  for (bool b : pick) mine += b;
  long g = c.exscan(mine);
  // No two particles overlap: neighbours are a apart and each moves at most sqrt(3) * jitter,
  // so 2 * 0.3 a + 2 * sqrt(3) * 0.05 a = 0.77 a < a.
  const double scale = 0.3 * a / spec.radius_max;
  const double jitter = 0.05 * a;
  for (long s = first; s < last; ++s) {
    if (!pick[s - first]) continue;
    const Vec3 st = lattice->site(s);
    const auto u = static_cast<std::uint64_t>(g);
    const Vec3 pos(st.x() + jitter * (2 * rng::uniform(seed, u, 1) - 1),
                   st.y() + jitter * (2 * rng::uniform(seed, u, 2) - 1),
                   st.z() + jitter * (2 * rng::uniform(seed, u, 3) - 1));
    const std::size_t i = e.particles().add_owned(g, pos, scale * spec.radius_of(seed, g), spec.density);
    e.particles().temp[i] = spec.temperature;
    ++g;
  }
  return scale;
}

}  // namespace rockdem
