#pragma once
// Migration: on rebuild steps every owned particle moves to the rank that owns its
// cell, with its persistent fields and the contact history it owns (style.md lesson 4).
#include "core/contact_lists.hpp"
#include "core/particles.hpp"
#include "parallel/comm.hpp"
#include "parallel/decomposition.hpp"

namespace rockdem {

// Requires no ghosts. Returns the number of particles this rank sent away.
long migrate(ParticleStore& p, ContactHistory& hist, const Decomposition& d, const Comm& c);

// Reorder owned particles (and their history) by decomposition cell, for memory locality.
void sort_owned_by_cell(ParticleStore& p, ContactHistory& hist, const Decomposition& d);

}  // namespace rockdem
