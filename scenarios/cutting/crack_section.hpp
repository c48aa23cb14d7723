#pragma once
// Where a cut's cracks lie, in a section across its tracks (the study's Fig. 15): the bonds
// broken during the cut whose break point lies in a band of x (along the tracks), seen in the
// y-z plane. Per cutter, the breaks within half a spacing of its track give its crack depth
// below the surface; the breaks in the ridge between neighbouring cutters (between the inner
// edges of their tips) tell whether the cracks of two cutters meet there, the chipping the
// study describes between its hobs; a profile across y gives the deepest break per strip.
#include <span>
#include <string>
#include <vector>

#include "core/vec.hpp"
#include "io/csv.hpp"
#include "scenarios/blocks/scenario_run.hpp"

namespace rockdem {

// One broken bond: where, and how (1 tension, 2 shear: the mode column of crack_columns()).
struct CrackPoint {
  Vec3 x = Vec3::Zero();
  int mode = 0;
};

// The cracks.csv rows of breaks at or after time t0 [s] (the cut's, not the genesis').
std::vector<CrackPoint> crack_points_since(const CsvTable& cracks, double t0);

struct CrackSectionSettings {
  double x_from = 0, x_to = 0;  // the band along the tracks [m]
  double surface = 0;           // z of the rock surface [m]
  std::vector<double> track_y;  // y of every track, ascending [m]
  double spacing = 0;           // S [m]
  double tip_width = 0;         // w [m]
  double y_from = 0, y_to = 0;  // the block across the tracks [m]
  double strip = 0;             // width of a profile strip [m]
};

// Depths below the surface of a set of breaks [m] (0 when there is none).
struct CrackDepth {
  long breaks = 0, tension = 0, shear = 0;
  double max_depth = 0, p90_depth = 0, mean_depth = 0;
};

struct CrackSection {
  std::vector<CrackDepth> cutters;    // |y - y_k| <= S / 2, per track
  CrackDepth ridge;                   // between the tips' inner edges of neighbouring tracks
  std::vector<double> strip_y;        // centre of each profile strip [m]
  std::vector<long> strip_breaks;     // breaks in the strip
  std::vector<double> strip_deepest;  // deepest break in the strip [m] (0: none)
};

CrackSection crack_section(std::span<const CrackPoint> breaks, const CrackSectionSettings& s);
Json crack_section_json(const CrackSection& c, const CrackSectionSettings& s);
// A markdown table of the per-cutter depths and the ridge.
std::string crack_section_markdown(const CrackSection& c);

}  // namespace rockdem
