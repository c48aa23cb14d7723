// Checkpoint file names in a folder: checkpoint_<step, 10 digits>.h5, so that name order is
// step order and a write in progress (.tmp) is never taken for a complete checkpoint.
#include <algorithm>
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "io/checkpoint/checkpoint.hpp"

namespace rockdem {

namespace fs = std::filesystem;

std::string checkpoint_file_name(long step) { return fmt::format("checkpoint_{:010d}.h5", step); }

std::vector<std::pair<long, std::string>> list_checkpoints(const std::string& dir) {
  std::vector<std::pair<long, std::string>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  static const std::regex re(R"(checkpoint_([0-9]+)\.h5)");
  for (const auto& de : fs::directory_iterator(dir, ec)) {
    const std::string name = de.path().filename().string();
    std::smatch m;
    if (de.is_regular_file(ec) && std::regex_match(name, m, re))
      out.emplace_back(std::stol(m[1].str()), de.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string latest_checkpoint(const std::string& dir) {
  const auto all = list_checkpoints(dir);
  if (all.empty())
    throw CheckpointError(fmt::format("--restart latest: no checkpoint in {} (looked for checkpoint_<step>.h5)", dir));
  return all.back().second;
}

}  // namespace rockdem
