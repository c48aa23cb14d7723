#pragma once
// The fixed names of the checkpoint file format and the in-memory layouts its columns rely
// on, shared by the writer, the verifier and the readers so they cannot drift apart. The
// layout itself is documented at the top of io/checkpoint.hpp (with kCheckpointLayoutVersion);
// the BondState columns are listed in core/bond_state_fields.hpp. Internal to io/checkpoint_*.
#include <bit>

#include "core/contact_state.hpp"
#include "core/vec.hpp"

namespace rockdem::ckpt {

static_assert(std::endian::native == std::endian::little,
              "checksums are computed over the in-memory bytes, which must match the little-endian file types");
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as N x 3 doubles");
// The /contacts columns list every member; this fails when a member is added, so the
// columns (and kCheckpointLayoutVersion) are updated with it.
static_assert(sizeof(ContactState) == sizeof(Vec3) + sizeof(double), "ContactState changed: update /contacts");

// The root attribute `format`: a file without it is not ours.
inline constexpr const char* kFormat = "rockdem checkpoint";
// The root attribute `checksum`: how to recompute the crc32 attributes without rockdem.
inline constexpr const char* kChecksumNote =
    "attribute crc32 on every dataset: CRC-32 (zlib polynomial) of the dataset's bytes as stored "
    "(little-endian), rows in order";

// Every group of the file; verification and `rockdem info` walk their members.
inline constexpr const char* kGroups[] = {"/particles", "/contacts",      "/bonds",    "/walls",
                                          "/engine",    "/decomposition", "/scenario", "/config"};

}  // namespace rockdem::ckpt
