#include "io/resources.hpp"

#include <cstdlib>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace rockdem {

namespace fs = std::filesystem;

namespace {
fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : exe.parent_path();
}
}  // namespace

std::vector<fs::path> resource_dirs(std::string_view kind) {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("ROCKDEM_SHARE"); env && *env) dirs.push_back(fs::path(env) / kind);
  const fs::path exe = executable_dir();
  if (!exe.empty()) {
    dirs.push_back(exe / "share" / "rockdem" / kind);                // build tree: build/rockdem
    dirs.push_back(exe.parent_path() / "share" / "rockdem" / kind);  // installed: PREFIX/bin/rockdem
  }
  return dirs;
}

std::optional<fs::path> find_resource(std::string_view kind, std::string_view name) {
  std::error_code ec;
  for (const fs::path& d : resource_dirs(kind))
    if (fs::is_regular_file(d / name, ec)) return d / name;
  return std::nullopt;
}

fs::path require_resource(std::string_view kind, std::string_view name) {
  if (auto p = find_resource(kind, name)) return *p;
  std::string where;
  for (const fs::path& d : resource_dirs(kind)) where += fmt::format("\n  {}", (d / name).string());
  throw std::runtime_error(
      fmt::format("cannot find {} file '{}'; looked in:{}\n(set ROCKDEM_SHARE to the "
                  "share/rockdem folder of a build or an installation)",
                  kind, name, where));
}

}  // namespace rockdem
