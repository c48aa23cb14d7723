#pragma once
// The contact-force fabric of the engine's packing over all ranks (core/contact_fabric.hpp),
// and its outputs: a JSON summary, and the rose diagrams as CSV rows for plotting.
#include <limits>

#include "core/contact_fabric.hpp"
#include "io/csv.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/scenario_run.hpp"

namespace rockdem {

// The ball-ball contacts with their midpoint in [lo, hi], summed over ranks. Collective.
ContactFabric global_contact_fabric(const Engine& e, const Vec3& lo, const Vec3& hi, int bins = 18);

Json contact_fabric_json(const ContactFabric& f);

// fabric.csv: one row per plane and bin (plane 0 xz, 1 yz, 2 xy; the bin's angles [deg], its
// contacts and its weight sum f |n_p|^2 [N]).
std::vector<std::string> fabric_columns();
void write_fabric_rows(const ContactFabric& f, CsvWriter& out);

}  // namespace rockdem
