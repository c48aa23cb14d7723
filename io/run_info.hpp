#pragma once
// What every run writes beside its results: the resolved configuration
// (resolved.toml), and run.json with the code version, git revision, seed, rank
// count, the command line and the start time. Rank 0 writes; others return.
#include <filesystem>
#include <string>

#include "parallel/comm.hpp"

namespace rockdem {

class Config;

// Create `dir` (rank 0) and wait for it on all ranks.
void make_output_dir(const Comm& comm, const std::filesystem::path& dir);
void write_run_info(const Comm& comm, const std::filesystem::path& dir, const Config& cfg, const std::string& scenario,
                    std::uint64_t seed, const std::string& command_line);
// Write `text` to dir/name atomically (temporary file + rename), rank 0 only.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace rockdem
