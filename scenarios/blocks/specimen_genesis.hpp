#pragma once
// A specimen made by the PFC genesis and kept for reuse, independent of the lab: the
// generated lattice (a new genesis starts there), the packed state (every material bonded
// onto it starts there) and the material modulus its geometry was made for. The lab builds
// its cylinders with it; a scenario that packs rock in a container of its own (the cutting
// model's disc) uses it the same way.
//
// The genesis runs at the genesis modulus E_g (pack.emod) and servoes the walls to
// pack.stress * E_g / E*: the same geometry, the same overlaps relative to the radii, as a
// genesis with the material's own E* at pack.stress, because linear contact forces scale
// with the modulus at fixed overlaps. A soft E_g keeps the genesis cheap (larger dt)
// whatever the material's stiffness. Valid for a frictionless genesis without gravity and
// contact.stiffness = "emod".
#include <memory>

#include "io/snapshot.hpp"
#include "scenarios/blocks/container.hpp"
#include "scenarios/blocks/genesis.hpp"
#include "scenarios/blocks/specimen_state.hpp"
#include "scenarios/blocks/stage_log.hpp"
#include "scenarios/blocks/thermal_config.hpp"

namespace rockdem {

struct GenesisSetup {
  ParticleSpec spec;
  PackSettings pack;
  double pack_emod = 0;               // genesis modulus E_g [Pa]
  double mass_scale = 1;              // quasi-static density scaling applied to the packed specimen
  HeatCapacitySetting heat_capacity;  // the balls' heat capacity, set on the packed specimen
};

// The genesis' own contact keys beside the material's ([contact]): its friction pack.fric (0,
// frictionless, by default), its modulus E_g = pack.emod and the material modulus its first
// geometry is made for, pack.genesis_for_emod (both by default the material's contact.emod).
// A genesis modulus other than that material modulus is refused (ConfigError) unless the
// genesis is frictionless and without gravity, where the scaling above holds.
struct GenesisModuli {
  double fric = 0;      // pack.fric
  double emod = 0;      // E_g, pack.emod [Pa]
  double for_emod = 0;  // pack.genesis_for_emod [Pa] (calibrated.toml sets it: a run rebuilds its specimen)
};
GenesisModuli read_genesis_moduli(Config& cfg, const EngineSettings& engine);

class SpecimenGenesis {
 public:
  // Generates the lattice in `box` (the engine holds the genesis contact law), initializes
  // the engine and runs the first genesis for the material modulus `material_emod`.
  // With a StageLog each genesis is its stage "genesis<count>" and the lattice and the
  // packing are saved specimens: a restart inside a genesis continues it, and a restart
  // after it takes the packing from its file and leaves the engine empty for the stage
  // that resumes.
  SpecimenGenesis(RunContext& ctx, Engine& e, const Container& box, const GenesisSetup& g, double material_emod,
                  StageLog* stages = nullptr);
  // A new genesis from the saved lattice, with the engine settings of the first one, for
  // another material modulus (a new specimen, as different as another seed).
  void remake(double material_emod);
  // The packed state back into the engine (particles, history, walls, clock); collective.
  void restore() const { packed().load(e_); }
  // The isotropic stress locked into the linear contacts when the packing is given the
  // contact modulus `emod` (pack.stress for the modulus the packing was made for).
  double locked_in_stress(double emod) const { return g_.pack.stress * emod / packed_for_emod_; }
  double packed_for_emod() const { return packed_for_emod_; }
  int count() const { return count_; }  // geneses run so far
  double elapsed() const { return rec_->elapsed(); }

 private:
  RunContext& ctx_;
  Engine& e_;
  const Container& box_;
  GenesisSetup g_;
  std::unique_ptr<PackRecorder> rec_;
  std::unique_ptr<SnapshotSeries> snaps_;
  StageLog* log_ = nullptr;
  SpecimenState lattice_;  // without a log (else the log keeps them)
  SpecimenState packed_;
  const SpecimenState& lattice() const { return log_ ? log_->specimen("lattice", e_) : lattice_; }
  const SpecimenState& packed() const { return log_ ? log_->specimen("packed", e_) : packed_; }
  std::string stage() const;
  // After a restart: genesis `n` is in the journal; takes its result (no engine work).
  bool replay_finished(int n);
  EngineSettings genesis_settings_;  // the engine's settings before any bonding (skin, law)
  double scale0_ = 1;
  double packed_for_emod_ = 0;
  int count_ = 0;
  void run(double material_emod);
};

}  // namespace rockdem
