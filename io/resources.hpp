#pragma once
// Files rockdem ships beside its executable: plot scripts (share/rockdem/plots) and
// reference data (share/rockdem/data). They are found relative to the running binary, so
// a build tree (build/rockdem with build/share/rockdem/...) and an installation
// (PREFIX/bin/rockdem with PREFIX/share/rockdem/...) work alike, wherever the source tree
// is. ROCKDEM_SHARE, when set, names the share/rockdem folder to use instead.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rockdem {

// The folders searched for share/rockdem/<kind>/, in order.
std::vector<std::filesystem::path> resource_dirs(std::string_view kind);
// The first existing <dir>/<name> over resource_dirs(kind), if any.
std::optional<std::filesystem::path> find_resource(std::string_view kind, std::string_view name);
// As find_resource, but throws std::runtime_error naming every place searched.
std::filesystem::path require_resource(std::string_view kind, std::string_view name);

}  // namespace rockdem
