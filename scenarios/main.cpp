// rockdem command line: `rockdem run [FILE.toml] [--set key=value]...`.
// Exit codes: 0 success, 2 bad input (configuration or usage), 1 runtime failure.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "io/config.hpp"
#include "io/log.hpp"
#include "io/run_info.hpp"
#include "rockdem_version.hpp"
#include "scenarios/default_config.hpp"
#include "scenarios/scenario.hpp"

using namespace rockdem;

namespace {

int run_command(const Comm& comm, const std::string& file, const std::vector<std::string>& sets,
                const std::string& output_override, const std::string& command_line) {
  Config cfg = file.empty() ? Config::from_string(kDefaultConfig, "<embedded default: examples/pack_specimen.toml>")
                            : Config::from_file(file);
  for (const auto& s : sets) cfg.set(s);
  const std::string scenario = cfg.get_string("run.scenario", "pack");
  const auto& reg = scenario_registry();
  const auto it = reg.find(scenario);
  if (it == reg.end()) {
    std::string names;
    for (const auto& [k, v] : reg) names += (names.empty() ? "" : ", ") + k;
    throw ConfigError(fmt::format("{}: key 'run.scenario': unknown scenario '{}' (known: {})", cfg.source(),
                                  scenario, names));
  }
  std::string out = cfg.get_string("run.output", "out/" + scenario);
  if (!output_override.empty()) out = output_override;
  const auto seed = static_cast<std::uint64_t>(cfg.get_int("run.seed", 1, Range::non_negative()));
  make_output_dir(comm, out);
  RunContext ctx{comm, cfg, out, seed, command_line};
  return it->second.run(ctx);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const Comm comm = Comm::world();
  log::set_rank(comm.rank);
  std::string command_line;
  for (int k = 0; k < argc; ++k) command_line += (k ? " " : "") + std::string(argv[k]);

  CLI::App app{fmt::format("rockdem {} - MPI-parallel bonded-particle DEM for thermo-mechanical rock cutting",
                           kVersion)};
  app.set_version_flag("--version", fmt::format("rockdem {} ({})", kVersion, kGitRevision));
  app.require_subcommand(1);
  auto* run = app.add_subcommand("run", "Run a scenario described by a TOML file (default: the embedded "
                                        "pack-and-settle specimen, examples/pack_specimen.toml)");
  std::string file, output;
  std::vector<std::string> sets;
  bool quiet = false;
  run->add_option("file", file, "Scenario file (TOML)")->check(CLI::ExistingFile);
  run->add_option("--set", sets, "Override a key: --set pack.porosity=0.38 (repeatable)");
  run->add_option("--output,-o", output, "Output folder (overrides run.output)");
  run->add_flag("--quiet,-q", quiet, "Only warnings and errors");
  auto* list = app.add_subcommand("scenarios", "List the scenarios run.scenario can name");
  auto* show = app.add_subcommand("default-config", "Print the embedded default scenario file");

  int rc = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    rc = comm.root() ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
    if (rc != 0) rc = 2;
    MPI_Finalize();
    return rc;
  }
  log::set_quiet(quiet);
  try {
    if (list->parsed()) {
      for (const auto& [name, info] : scenario_registry()) log::info("{:<16} {}", name, info.summary);
    } else if (show->parsed()) {
      if (comm.root()) std::cout << kDefaultConfig;
    } else if (run->parsed()) {
      rc = run_command(comm, file, sets, output, command_line);
    }
  } catch (const ConfigError& e) {
    // Configuration is parsed identically on every rank, so every rank lands here: report once.
    if (comm.root()) std::cerr << "rockdem: error: " << e.what() << "\n";
    rc = 2;
  } catch (const std::exception& e) {
    // Possibly on one rank only: the others may be inside a collective, so abort the job.
    log::error_any_rank(e.what());
    MPI_Abort(comm.comm, 1);
  }
  MPI_Finalize();
  return rc;
}
