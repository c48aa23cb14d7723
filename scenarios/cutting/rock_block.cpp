#include "scenarios/cutting/rock_block.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rockdem {

RockBlock::RockBlock(Engine& e, const Container& box) : e_(e), box_(box) {
  if (box.shape() != Container::Shape::kBox || box.lateral().size() != 4)
    throw std::invalid_argument("rock block: the container must be a box");
}

const PlaneWall& RockBlock::plane(int k) const { return std::get<PlaneWall>(e_.walls()[box_.lateral()[k]].shape); }

long RockBlock::fix_base_layer() {
  ParticleStore& p = e_.particles();
  const double base = std::get<PlaneWall>(e_.walls()[box_.bottom()].shape).point.z();
  long n = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.x[i].z() - p.r[i] <= base) {
      p.flags[i] |= kFixedVelocity;
      p.v[i] = p.w[i] = Vec3::Zero();
      ++n;
    }
  return e_.comm().sum(n);
}

void RockBlock::open_top() {
  auto& top = std::get<PlaneWall>(e_.walls()[box_.top()].shape);
  // Ten block sizes up: out of every ball's reach, and of the neighbour search.
  top.point.z() += 10.0 * std::max({length(), width(), top.point.z()});
  top.velocity = Vec3::Zero();
  e_.request_rebuild();
}

double RockBlock::surface_height() const {
  const ParticleStore& p = e_.particles();
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) r_max = std::max(r_max, p.r[i]);
  const double side = 4.0 * e_.comm().max(r_max);
  const double x0 = plane(0).point.x(), y0 = plane(2).point.y();
  const int nx = std::max(1, static_cast<int>(length() / side)), ny = std::max(1, static_cast<int>(width() / side));
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  std::vector<double> top(static_cast<std::size_t>(nx) * ny, kNone);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const int cx = std::clamp(static_cast<int>((p.x[i].x() - x0) / length() * nx), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((p.x[i].y() - y0) / width() * ny), 0, ny - 1);
    double& t = top[static_cast<std::size_t>(cy) * nx + cx];
    t = std::max(t, p.x[i].z() + p.r[i]);
  }
  e_.comm().max_in_place(top);
  std::erase(top, kNone);
  if (top.empty()) throw std::runtime_error("rock block: no ball in the block");
  const auto mid = top.begin() + static_cast<std::ptrdiff_t>(top.size() / 2);
  std::nth_element(top.begin(), mid, top.end());
  return *mid;
}

double RockBlock::length() const { return plane(1).point.x() - plane(0).point.x(); }
double RockBlock::width() const { return plane(3).point.y() - plane(2).point.y(); }
double RockBlock::y_low() const { return plane(2).point.y(); }
double RockBlock::entry_x() const { return plane(0).point.x(); }

double RockBlock::face_area(int k, double height) const { return (k < 2 ? width() : length()) * height; }

double RockBlock::lateral_stress(double height) const {
  double f = 0.0, a = 0.0;
  for (int k = 0; k < 4; ++k) {
    f += e_.walls()[box_.lateral()[k]].normal_force;
    a += face_area(k, height);
  }
  return f / a;
}

StepHook RockBlock::confinement_hook(const ServoParams& sp, double height) const {
  return [this, sp, height](Engine& e) {
    for (int k = end_faces_held_ ? 2 : 0; k < 4; ++k) {
      const int w = box_.lateral()[k];
      const double area = face_area(k, height);
      const double v = servo_velocity(sp, e.walls()[w].normal_force / area, area, e.walls()[w].stiffness_sum, e.dt());
      auto& pl = std::get<PlaneWall>(e.walls()[w].shape);
      pl.velocity = -v * pl.normal;  // positive: away from the rock, against the wall's normal
    }
  };
}

void RockBlock::hold_end_faces() {
  end_faces_held_ = true;
  for (int k = 0; k < 2; ++k) std::get<PlaneWall>(e_.walls()[box_.lateral()[k]].shape).velocity = Vec3::Zero();
}

}  // namespace rockdem
