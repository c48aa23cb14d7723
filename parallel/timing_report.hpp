#pragma once
// The end-of-run table users of LAMMPS know: per phase min/avg/max seconds over ranks,
// %varavg (max-min over avg) and %total, then Nlocal/Nghost/Neighs min/avg/max and the
// throughput. Collective; returns the text on rank 0 (empty elsewhere).
//
// The rows are the engine's phase timers (core/timers.hpp) from the engine's construction
// or the last timers().reset() up to this call: exactly one phase runs at any time, so on
// each rank the rows add up to that wall time (the Total row). The hooks' time is the
// Control row, broken down by hook name below it (PhaseTimers::shares).
#include <string>

#include "parallel/engine.hpp"

namespace rockdem {

std::string timing_report(const Engine& e, long steps);

}  // namespace rockdem
