#include "scenarios/cutting/cutter_set.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace rockdem {

namespace {
void set_pose(MeshWall& m, const CutterPose& p) {
  m.position = p.centre;
  m.orientation = Eigen::Quaterniond(p.rotation);
  m.velocity = p.velocity;
  m.angular_velocity = p.omega;
}
}  // namespace

CutterSet::CutterSet(Engine& e, const MeshWall& prototype, std::vector<LinearTrack> tracks, double fric,
                     std::optional<double> temperature)
    : e_(e),
      tracks_(std::move(tracks)),
      height_(tracks_.size(), 0.0),
      vz_(tracks_.size(), 0.0),
      first_wall_(static_cast<int>(e.walls().size())) {
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    Wall w = Wall::make(fmt::format("cutter{}", k), prototype, fric);
    w.temperature = temperature;
    e.walls().push_back(std::move(w));
  }
  place(0.0);
  e.request_rebuild();  // the new walls enter the wall lists
}

void CutterSet::place(double t) {
  for (int k = 0; k < size(); ++k) {
    CutterPose p = linear_pose(tracks_[k], t, height_[k]);
    p.velocity.z() += vz_[k];
    set_pose(std::get<MeshWall>(e_.walls()[wall(k)].shape), p);
  }
}

StepHook CutterSet::drive_hook(double t0) {
  return [this, t0](Engine& e) { place(e.time() - t0); };
}

StepHook CutterSet::force_servo_hook(const ServoParams& sp) {
  return [this, sp](Engine& e) {
    for (int k = 0; k < size(); ++k) {
      const Wall& w = e.walls()[wall(k)];
      height_[k] += vz_[k] * e.dt();  // the move of the step just taken (the next place() starts there)
      vz_[k] = w.contacts > 0 ? servo_velocity(sp, w.force.z(), 1.0, w.stiffness_sum, e.dt()) : 0.0;
    }
  };
}

void CutterSet::set_servo_state(const ServoState& s) {
  if (s.height.size() != tracks_.size() || s.vz.size() != tracks_.size())
    throw std::invalid_argument(
        fmt::format("cutter servo state of {} cutters for a set of {}", s.height.size(), tracks_.size()));
  height_ = s.height;
  vz_ = s.vz;
}

CutterLoad CutterSet::load(int k, double t) const {
  const CutterPose p = linear_pose(tracks_[k], t, height_[k]);
  const Wall& w = e_.walls()[wall(k)];
  CutterLoad l;
  l.normal = w.force.dot(Vec3::UnitZ());
  l.rolling = -w.force.dot(p.travel);
  l.side = w.force.dot(p.side);
  l.moment = Vec3(w.moment.dot(p.travel), w.moment.dot(p.side), w.moment.z());
  l.contacts = w.contacts;
  return l;
}

TouchTemperature CutterSet::touching_temperature(int k) const {
  const ParticleStore& p = e_.particles();
  const WallPairList& wl = e_.wall_pairs();
  const auto me = static_cast<std::uint16_t>(wall(k));
  double n = 0.0, sum = 0.0, hi = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n_owned && i + 1 < wl.offset.size(); ++i) {
    bool touching = false;
    for (std::uint32_t j = wl.offset[i]; j < wl.offset[i + 1]; ++j)
      touching |= wl.wall[j] == me && wl.state[j].fn > 0.0;
    if (!touching) continue;
    n += 1.0;
    sum += p.temp[i];
    hi = std::max(hi, p.temp[i]);
  }
  TouchTemperature out;
  out.n = static_cast<long>(e_.comm().sum(n));
  const double s = e_.comm().sum(sum);
  out.max = e_.comm().max(hi);
  if (out.n > 0)
    out.mean = s / static_cast<double>(out.n);
  else
    out.max = 0.0;
  return out;
}

}  // namespace rockdem
