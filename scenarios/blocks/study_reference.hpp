#pragma once
// The founding study's numbers (Pan et al. 2024, Appl. Sci. 14, 2258) that the lab
// scenarios print beside their own results and `calibrate` aims at by default. They are
// data, read at run time from data/pan2024_reference.toml (share/rockdem/data/ beside the
// binary: io/resources.hpp), not constants in the code.
#include <filesystem>
#include <string>
#include <vector>

namespace rockdem {

// One measured quantity: the laboratory value and the study's own PFC3D value.
struct LabAndModel {
  double lab = 0, pfc3d = 0;
};

// Table 1: the calibration targets at room temperature.
struct StudyTable1 {
  double temperature_c = 25;
  LabAndModel e_gpa, ucs_mpa, friction_angle_deg;
};

// One row of Tables 3 (friction angle) and 4 (UCS): specimens heated to temperature_c.
struct StudyHotRow {
  double temperature_c = 0;
  LabAndModel friction_angle_deg, ucs_mpa;
};

// One run of Table 6, the cutting simulations' orthogonal design.
struct StudyCutRow {
  int run = 0;
  double temperature_c = 0, penetration_mm = 0, spacing_mm = 0, confinement_mpa = 0;
  double mnf_kn = 0, se_mj_m3 = 0;
};

struct StudyReference {
  std::string citation;
  std::filesystem::path file;  // where it was read from
  StudyTable1 table1;
  std::vector<StudyHotRow> tables34;
  double fmax_cold_n = 0, fmax_hot_n = 0;  // Fig. 10: largest contact force, cold and hot
  std::vector<StudyCutRow> table6;
  // The row of Tables 3-4 within half a degree of t_c, or null.
  const StudyHotRow* hot_row(double t_c) const;
  // The runs of Table 6 at this penetration and spacing (within 0.05 mm), any temperature
  // and confinement.
  std::vector<StudyCutRow> cut_rows(double penetration_mm, double spacing_mm) const;
};

// Parses a reference file; throws ConfigError naming the file and the key on bad content.
StudyReference read_study_reference(const std::filesystem::path& file);
// The shipped data/pan2024_reference.toml, read once.
const StudyReference& study_reference();

}  // namespace rockdem
