#pragma once
// The bonded material ([bond] table): parallel-bond micro-parameters of PFC's linear
// pbond model, with Pan et al. (2024) Table 2 as the defaults.
#include "core/bond_params.hpp"
#include "io/config.hpp"

namespace rockdem {

BondParams read_bond_params(Config& cfg, std::uint64_t seed);

}  // namespace rockdem
