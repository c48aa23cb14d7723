#pragma once
// The virtual rock lab shared by `compression` and `calibrate`: a packed specimen, then
// any number of "bond it with these micro-parameters and run the UCS / triaxial tests"
// sessions, each starting from the same packing (made again only when E* moves far).
#include <functional>
#include <memory>
#include <vector>

#include "core/bond_params.hpp"
#include "io/csv.hpp"
#include "io/snapshot.hpp"
#include "scenarios/blocks/loading_test.hpp"
#include "scenarios/blocks/scenario_run.hpp"
#include "scenarios/blocks/specimen_genesis.hpp"
#include "scenarios/blocks/specimen_state.hpp"
#include "scenarios/scenario.hpp"

namespace rockdem {

struct MicroParams {
  double emod = 1.2e9;  // linear-part effective modulus E* [Pa]
  double kratio = 1.0;  // linear-part kn/ks
  double fric = 0.97;   // ball-ball friction of the bonded material
  BondParams bond;      // parallel bonds (emod, kratio, strengths, friction angle, theta_b)
};

struct LabSetup {
  ParticleSpec spec;
  EngineSettings engine;
  PackSettings pack;
  MicroParams micro;
  std::vector<double> confinements{0.0};
  LoadingSettings loading;
  // The genesis' friction and moduli (pack.fric, pack.emod, pack.genesis_for_emod). A soft
  // genesis modulus E_g keeps the genesis cheap (larger dt) whatever the material's stiffness.
  GenesisModuli genesis;
  // Re-genesis when a new E* would change the locked-in isotropic stress of the packing by
  // more than this factor (pack.regenesis_factor; a new genesis is a new specimen, as
  // different as another seed, so it is kept for large moves); below it the packing is reused.
  double regenesis_factor = 1.5;
  long relax_steps = 2000;
  double mass_scale = 1.0;
  HeatCapacitySetting heat_capacity;
};

LabSetup read_lab_setup(Config& cfg, std::uint64_t seed);

struct LabOutcome {
  long particles = 0, bonds = 0;
  double porosity = 0;
  double locked_in_stress = 0;  // isotropic stress locked into the linear contacts [Pa]
  std::vector<LoadingResult> tests;
  MohrCoulombFit mc;
  const LoadingResult* ucs() const;
};

class Lab {
 public:
  // Packs the specimen (genesis) and keeps the packed state. With a StageLog every stage
  // (the genesis, each bonding, conditioning and test) is resumable: a restart skips what
  // its journal holds and continues the stage its checkpoint was written in.
  Lab(RunContext& ctx, const LabSetup& setup, StageLog* log = nullptr);
  // Bond the packing with `m` and run every confinement. Curve and crack rows are tagged
  // with test numbers starting at `first_test`. `condition`, if given, treats the bonded
  // specimen before the tests (e.g. heating it: scenarios/blocks/furnace.hpp); every test starts
  // from the conditioned state.
  using Conditioning = std::function<void(Engine&, const Container&)>;
  // With a StageLog, `condition` is called after a restart too and must then skip (or
  // continue) its own stages through the log (heat_specimen does).
  // `confinements`, if not empty, replaces the setup's list. `session` names this call's
  // stages in the StageLog (bond<session>, condition<session>; tests by their number), so
  // it must differ between calls of one run.
  LabOutcome run(const MicroParams& m, CsvWriter& curves, CsvWriter& cracks, int first_test = 0,
                 const Conditioning& condition = {}, const std::vector<double>& confinements = {},
                 const std::string& session = "");
  // Only the first part of run(): restore the packing (a new genesis first when m.emod is
  // more than pack.regenesis_factor from the modulus it was made for), bond it with `m`,
  // relax. Returns the particle and bond counts, the porosity and the locked-in stress.
  // After a restart that finished it, only sets the material's laws (the bonds are in the
  // checkpoint the next stage restores).
  LabOutcome bond(const MicroParams& m, const std::string& session = "");
  StageLog* stages() const { return log_; }
  // The isotropic stress locked into the linear contacts when the packing is bonded with
  // contact modulus `emod` (pack.stress for the modulus the packing was made for).
  double locked_in_stress(double emod) const { return genesis_->locked_in_stress(emod); }
  Engine& engine() { return *engine_; }
  const Container& container() const { return *box_; }
  double elapsed() const { return genesis_->elapsed(); }
  // The material modulus the current packing's geometry is made for, and how many geneses
  // have been run (a new one is a new specimen, as different as another seed).
  double packed_for_emod() const { return genesis_->packed_for_emod(); }
  int geneses() const { return genesis_->count(); }

 private:
  RunContext& ctx_;
  LabSetup setup_;
  StageLog* log_ = nullptr;
  void set_material_laws(const MicroParams& m);
  std::unique_ptr<Engine> engine_;
  std::unique_ptr<Container> box_;
  std::unique_ptr<SpecimenGenesis> genesis_;
};

// One sentence on the specimen's resolution (size, particle count, radii, the study's L/R rule).
std::string specimen_description(const LabSetup& s, long particles);
// The study's Table 1 layout (markdown): quantity | lab | Pan et al. | rockdem | error.
std::string table1_markdown(const LabOutcome& o);
// The summary of a lab session (summary.json of `compression` and `calibrate`, one entry
// per temperature in `hot_compression`).
Json lab_summary(const LabOutcome& o, double seconds, int ranks);

}  // namespace rockdem
