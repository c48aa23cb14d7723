#pragma once
// The stages of specimen genesis (grow, settle, servo) and their recorder, shared by
// `pack` and later by the bonded-specimen genesis.
#include "io/csv.hpp"
#include "io/snapshot.hpp"
#include "scenarios/container.hpp"
#include "scenarios/progress.hpp"
#include "scenarios/scenario.hpp"

namespace rockdem {

struct PackSettings {
  Container::Shape shape = Container::Shape::kCylinder;
  Vec3 size{0.05, 0.05, 0.1};   // cylinder: diameter, diameter, height
  double porosity = 0.37;       // target porosity of the radius expansion
  double wall_fric = 0.0;
  int growth_stages = 20;
  long stage_steps = 400;
  double ratio_tol = 1e-3;      // unbalanced-force ratio at equilibrium
  long settle_steps_max = 20000;
  double stress = 1.0e5;        // isotropic servo stress [Pa]; 0 skips the servo stage
  double stress_tol = 0.01;     // relative
  double servo_alpha = 0.5;
  double servo_vmax = 0.05;     // [m/s]
  long servo_steps_max = 40000;
  long check_every = 100;
  long output_every = 500;
  long snapshot_every = 0;      // 0: only the final snapshot
  double progress_seconds = 10.0;
};

PackSettings read_pack_settings(Config& cfg);

// Writes timeseries.csv rows and the progress line.
class PackRecorder {
 public:
  PackRecorder(RunContext& ctx, Engine& e, const Container& box);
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
};

PackResult run_pack_stages(Engine& e, const Container& box, const ParticleSpec& spec, const PackSettings& ps,
                           double scale0, std::uint64_t seed, PackRecorder& rec, SnapshotSeries& snaps);

}  // namespace rockdem
