#pragma once
// Dataset checksums for checkpoints: CRC-32 (the zlib / IEEE 802.3 polynomial) of a
// global array's bytes as stored in the file (little-endian, rows in order).
//
// Scalable and independent of the rank count: each rank computes the CRC of its own
// contiguous block of rows, and the blocks' (crc, length) pairs are combined in rank
// order (crc32_combine), which gives exactly the CRC of the whole array in one pass. So a
// file written on 2 ranks is verified on 1 or 3 ranks, and by `rockdem info`.
#include <cstddef>
#include <cstdint>

#include "parallel/comm.hpp"

namespace rockdem {

// CRC-32 of `n` bytes continuing from `crc` (start with 0).
std::uint32_t crc32_bytes(std::uint32_t crc, const void* data, std::size_t n);
// CRC of the concatenation A|B from crc(A), crc(B) and the length of B.
std::uint32_t crc32_join(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t len_b);
// Collective: the CRC of the concatenation of every rank's block, in rank order, from
// this rank's block CRC and length. The same value on every rank.
std::uint32_t crc32_across_ranks(const Comm& comm, std::uint32_t local_crc, std::uint64_t local_len);

}  // namespace rockdem
