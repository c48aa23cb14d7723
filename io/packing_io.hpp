#pragma once
// Plain-text packings (one particle per line: gid x y z r, SI units) so a packing made by
// one run can seed another, or another code (LAMMPS/LIGGGHTS data files for the
// benchmarks). Writing gathers to rank 0; reading is done by every rank, each keeping
// the gids with gid % size == rank (Engine::initialize then moves them to their owners).
#include <string>

#include "core/particles.hpp"
#include "parallel/comm.hpp"

namespace rockdem {

void write_packing(const Comm& comm, const ParticleStore& p, const std::string& path);
// Adds the particles to `p` with the given density; returns the global count read.
long read_packing(const Comm& comm, ParticleStore& p, const std::string& path, double density);
// LAMMPS "atom_style sphere" data file (diameter, density), for the peer benchmarks.
void write_lammps_data(const Comm& comm, const ParticleStore& p, const std::string& path, double density,
                       const double box_lo[3], const double box_hi[3]);

}  // namespace rockdem
