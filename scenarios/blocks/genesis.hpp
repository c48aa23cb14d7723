#pragma once
// The stages of specimen genesis (grow, settle, servo) and their recorder, shared by
// `pack` and later by the bonded-specimen genesis.
#include "io/checkpoint/checkpointer.hpp"
#include "io/csv.hpp"
#include "io/snapshot.hpp"
#include "scenarios/blocks/container.hpp"
#include "scenarios/blocks/progress.hpp"
#include "scenarios/scenario.hpp"

namespace rockdem {

struct PackSettings {
  Container::Shape shape = Container::Shape::kCylinder;
  Vec3 size{0.05, 0.05, 0.1};  // cylinder: diameter, diameter, height
  double porosity = 0.37;      // target porosity of the radius expansion
  double wall_fric = 0.0;
  int growth_stages = 20;
  long stage_steps = 400;
  double ratio_tol = 1e-3;  // unbalanced-force ratio at equilibrium
  long settle_steps_max = 20000;
  double stress = 1.0e5;     // isotropic servo stress [Pa]; 0 skips the servo stage
  double stress_tol = 0.01;  // relative
  double servo_alpha = 0.5;
  double servo_vmax = 0.05;  // [m/s]
  long servo_steps_max = 40000;
  long check_every = 100;
  long output_every = 500;
  long snapshot_every = 0;  // 0: only the final snapshot
  double progress_seconds = 10.0;
};

PackSettings read_pack_settings(Config& cfg);

// Writes timeseries.csv rows and the progress line. resume_after_step >= 0: a restart from
// a checkpoint at that step keeps the file's rows up to it and appends.
class PackRecorder {
 public:
  PackRecorder(RunContext& ctx, Engine& e, const Container& box, long resume_after_step = -1);
  void record(int stage, const ContainerState& cs, const GlobalStats& g);
  Progress& progress() { return progress_; }
  double elapsed() const { return progress_.elapsed(); }

 private:
  Engine& e_;
  CsvWriter csv_;
  Progress progress_;
};

struct PackResult {
  bool converged = false;
  bool stopped = false;  // a signal or the wall-time budget stopped it (checkpoint written)
};

// Where the genesis is, saved in checkpoints as scenario values so that a restart resumes
// in the middle of a stage: stage 1 = radius growth (step `growth` of growth_stages),
// 2 = cycling to equilibrium, 3 = servo, 4 = finished; `steps_done` steps of the current
// stage (growth step) have been taken. `converged`: the settle stage's result.
struct PackPosition {
  int stage = 1;
  int growth = 1;
  long steps_done = 0;
  bool converged = false;
  ScenarioState to_state(double scale0) const;
  static PackPosition from_state(const ScenarioState& s);
};

// Runs the stages from `from` (default: the beginning). With a Checkpointer, calls its
// maybe_write after every step; when it asks to stop, returns with stopped = true.
PackResult run_pack_stages(Engine& e, const Container& box, const ParticleSpec& spec, const PackSettings& ps,
                           double scale0, std::uint64_t seed, PackRecorder& rec, SnapshotSeries& snaps,
                           Checkpointer* ck = nullptr, const PackPosition& from = {});

}  // namespace rockdem
