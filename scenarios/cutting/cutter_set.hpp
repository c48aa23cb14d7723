#pragma once
// The disc cutters of a linear cut as mesh walls of the engine (physics.md §13.1): each one
// follows its closed-form pose (cutter_motion.hpp), set before every step from the clock,
// so the cutters never drift from their tracks whatever the step count or a restart; and
// each one's load is read in its own frame: F_N = F_w . z, F_R = -F_w . t, F_S = F_w . b.
// Under force control a servo on F_N moves each cutter up or down from its track; its height
// offset is then the one integrated quantity of the pose.
#include <optional>
#include <string>
#include <vector>

#include "core/servo.hpp"
#include "parallel/engine.hpp"
#include "scenarios/cutting/cutter_motion.hpp"

namespace rockdem {

// One cutter's load, from the wall loads summed over ranks in the last step.
struct CutterLoad {
  double normal = 0, rolling = 0, side = 0;  // F_N, F_R, F_S [N]
  Vec3 moment = Vec3::Zero();                // about the disc centre, in (t, b, z) [N m]
  long contacts = 0;
};

// The temperatures of the balls touching a wall [K]; n == 0 when none does.
struct TouchTemperature {
  long n = 0;
  double mean = 0, max = 0;
};

class CutterSet {
 public:
  // Appends one mesh wall per track to the engine (named "cutter0", "cutter1", ...), each a
  // copy of `prototype` (sharing its geometry) at its pose at cut time 0. `temperature`, if
  // given, makes every cutter a fixed-temperature wall [K]. The engine rebuilds next step.
  CutterSet(Engine& e, const MeshWall& prototype, std::vector<LinearTrack> tracks, double fric,
            std::optional<double> temperature);

  int size() const { return static_cast<int>(tracks_.size()); }
  int wall(int k) const { return first_wall_ + k; }
  const LinearTrack& track(int k) const { return tracks_[k]; }
  // Every cutter at its pose at cut time t (time since the cut began) [s].
  void place(double t);
  // A controller for HookPoint::kBeforeStep: place(e.time() - t0) before the step's move.
  StepHook drive_hook(double t0);
  // A controller for HookPoint::kAfterForces (force control): every cutter touching the rock
  // moves vertically at servo_velocity(sp, F_N, 1, sum kn, dt) (sp.target the normal force
  // [N]; positive: up, away from the rock); a cutter touching nothing keeps its height.
  StepHook force_servo_hook(const ServoParams& sp);
  // How far cutter k has been raised above its track by the servo [m] (0 under penetration control).
  double height_offset(int k) const { return height_[k]; }
  // The force servo's state: every cutter's height offset [m] and vertical velocity [m/s], what
  // a checkpoint keeps beside the cutters' walls (their poses, motions and loads).
  struct ServoState {
    std::vector<double> height, vz;
  };
  ServoState servo_state() const { return {height_, vz_}; }
  // Throws std::invalid_argument for a state of another number of cutters.
  void set_servo_state(const ServoState& s);
  CutterLoad load(int k, double t) const;
  TouchTemperature touching_temperature(int k) const;  // collective

 private:
  Engine& e_;
  std::vector<LinearTrack> tracks_;
  std::vector<double> height_, vz_;  // servo height offset [m] and vertical velocity [m/s]
  int first_wall_ = 0;
};

}  // namespace rockdem
