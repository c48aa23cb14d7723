#pragma once
// The keys of the `cutting` scenario: the rock block ([particles], [contact], [bond],
// [specimen] box, [pack], [thermal]), the cut ([cut]), the cutters ([cutter]) and the rock's
// strengths for the CSM estimate ([csm]).
#include <optional>
#include <string>

#include "core/bond_params.hpp"
#include "core/cutter_profile.hpp"
#include "scenarios/blocks/genesis.hpp"
#include "scenarios/blocks/specimen_genesis.hpp"
#include "scenarios/blocks/thermal_config.hpp"
#include "scenarios/cutting/csm_estimate.hpp"

namespace rockdem {

struct CutSettings {
  int cutters = 2;
  double spacing = 0.070;      // S, across the track [m]
  double speed = 1.0;          // along +x [m/s]
  double penetration = 0.005;  // below the block's surface [m]; force control: at the start
  bool force_control = false;  // a servo on F_N instead of a fixed penetration
  double normal_force = 0.0;   // the servo's target per cutter [N]
  double force_alpha = 0.1;    // fraction of the force error corrected per step
  double force_vmax = 0.05;    // vertical speed limit [m/s]
  double length = 0.0;         // travel of the centre [m]
  double confinement = 0.0;    // lateral wall stress [Pa]; 0: walls fixed
  double servo_alpha = 0.5;
  double servo_vmax = 0.05;    // [m/s]
  bool hold_end_faces = true;  // the entry and far walls fixed during the cut
  long relax_steps = 2000;     // after bonding, in the closed box
  long settle_steps = 2000;    // after opening the top, at the confinement
  long record_every = 20;      // steps between rows of forces.csv
  long output_every = 500;     // steps between snapshots
  double progress_seconds = 10.0;
};

struct CutterSettings {
  CutterProfile profile;
  std::string stl;         // a mesh file instead of the generated profile (mesh frame as the profile's)
  double stl_scale = 1.0;  // STL coordinates x this = metres
  double fric = 0.3;
  std::optional<double> temperature;  // fixed cutter temperature [K]; none: no heat
};

struct CuttingSetup {
  ParticleSpec spec;
  EngineSettings engine;
  PackSettings pack;
  BondParams bond;
  GenesisModuli genesis;  // pack.fric, pack.emod, pack.genesis_for_emod
  double mass_scale = 1.0;
  HeatCapacitySetting heat_capacity;
  CutSettings cut;
  CutterSettings cutter;
  CsmInput csm;  // strengths, C and psi (geometry filled in by the scenario)
};

CuttingSetup read_cutting_setup(Config& cfg, std::uint64_t seed);

}  // namespace rockdem
