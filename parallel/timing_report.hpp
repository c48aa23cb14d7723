#pragma once
// The end-of-run table users of LAMMPS know: per phase min/avg/max seconds over ranks,
// %varavg (max-min over avg) and %total, then Nlocal/Nghost/Neighs min/avg/max and the
// throughput. Collective; returns the text on rank 0 (empty elsewhere).
#include <string>

#include "parallel/engine.hpp"

namespace rockdem {

std::string timing_report(const Engine& e, double loop_seconds, long steps);

}  // namespace rockdem
