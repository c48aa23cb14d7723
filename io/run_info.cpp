#include "io/run_info.hpp"

#include <chrono>
#include <ctime>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/config.hpp"
#include "rockdem_version.hpp"

namespace rockdem {

void make_output_dir(const Comm& comm, const std::filesystem::path& dir) {
  int ok = 1;
  std::string err;
  if (comm.root()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      ok = 0;
      err = ec.message();
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm.comm);
  if (!ok) throw std::runtime_error(fmt::format("{}: cannot create output folder ({})", dir.string(), err));
}

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot open for writing", tmp));
    out << text;
    if (!out.flush()) throw std::runtime_error(fmt::format("{}: write failed", tmp));
  }
  std::filesystem::rename(tmp, path);
}

void write_run_info(const Comm& comm, const std::filesystem::path& dir, const Config& cfg, const std::string& scenario,
                    std::uint64_t seed, const std::string& command_line) {
  if (!comm.root()) return;
  write_text_atomic(dir / "resolved.toml", fmt::format("# rockdem {} ({}) resolved configuration of {}\n{}\n", kVersion,
                                                       kGitRevision, cfg.source(), cfg.resolved_toml()));
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const nlohmann::ordered_json info{{"code", "rockdem"},
                                    {"version", kVersion},
                                    {"git", kGitRevision},
                                    {"scenario", scenario},
                                    {"config_source", cfg.source()},
                                    {"seed", seed},
                                    {"ranks", comm.size},
                                    {"started", stamp},
                                    {"command", command_line}};
  write_text_atomic(dir / "run.json", info.dump(2) + "\n");
}

}  // namespace rockdem
