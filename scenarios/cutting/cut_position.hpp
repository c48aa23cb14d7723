#pragma once
// Where a cut is, in the journal of its StageLog (scenarios/blocks/stage_log.hpp), so that a
// restart goes on from any stage as if the run had never stopped. The stages: "genesis1" (the
// block's genesis, SpecimenGenesis), "bond" (bonding, then relaxing in the closed box), "settle"
// (the top open, the lateral walls at the confinement) and "cut".
//  - BlockState: the block as bonding and settling leave it, the result of "bond" and "settle"
//    (and, with the steps done, the position of a restart inside them);
//  - CutPosition: the position of the cut in progress: where it began, the cutters' force servo,
//    the last snapshot and the force history (the rows of forces.csv the summary's statistics,
//    work and penetrations are computed from, every value exact in the journal's JSON).
#include <vector>

#include "scenarios/blocks/scenario_run.hpp"

namespace rockdem {

struct BlockState {
  long particles = 0, bonds = 0;
  long base_balls = 0;  // held still on the bottom wall (RockBlock::fix_base_layer)
  double porosity = 0;
  double skin = 0;             // the neighbour skin after bonding (install_bonds may widen it) [m]
  double confine_height = 0;   // the surface when the top was opened: the confinement's faces [m]
  double surface = 0;          // the free surface after settling: the cut's reference [m]
  double lateral_stress = 0;   // before the cut [Pa]
  double entry_x = 0;          // the entry face after settling, where the cut starts [m]
  double genesis_seconds = 0;  // wall time of the genesis [s]

  Json to_json() const;
  static BlockState from_json(const Json& j);
};

struct CutPosition {
  // Where the cut began.
  double t0 = 0;  // simulated time [s]
  long step0 = 0;
  long broken_tension0 = 0, broken_shear0 = 0;  // bond breaks before the cut
  long last_snapshot = -1;                      // step of the last snapshot of the cut
  double cut_seconds = 0;                       // wall time of the cut so far [s]
  std::vector<double> servo_height, servo_vz;   // CutterSet::ServoState
  // One row per record: time, travel, then per cutter F_N, F_R, F_S, M_b, the largest
  // touching temperature and the penetration (CutRecorder).
  std::vector<std::vector<double>> history;

  Json to_json() const;
  static CutPosition from_json(const Json& j);
};

}  // namespace rockdem
