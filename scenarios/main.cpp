// rockdem command line: `rockdem run [FILE.toml] [--set key=value]... [--restart latest|PATH]`,
// `rockdem info CHECKPOINT.h5`, `rockdem calibrate FILE.toml`, `rockdem gap FILE.toml`.
// Exit codes: 0 success, 2 bad input (configuration, usage, or an unusable checkpoint),
// 1 runtime failure, 75 stopped by SIGTERM/SIGINT or the wall-time budget after writing a
// checkpoint (continue with --restart latest).
#include <malloc.h>
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/checkpoint/checkpoint.hpp"
#include "io/checkpoint/checkpointer.hpp"
#include "io/checkpoint/stop_signal.hpp"
#include "io/config.hpp"
#include "io/log.hpp"
#include "io/run_info.hpp"
#include "rockdem_version.hpp"
#include "scenarios/blocks/stage_log.hpp"
#include "scenarios/default_config.hpp"
#include "scenarios/scenario.hpp"

using namespace rockdem;

namespace {

int run_command(const Comm& comm, const std::string& file, const std::vector<std::string>& sets,
                const std::string& output_override, const std::string& command_line, const std::string& restart,
                const std::string& force_scenario = {}) {
  Config cfg = file.empty()
                   ? Config::from_string(kDefaultConfig, fmt::format("<embedded default: {}>", kDefaultConfigName))
                   : Config::from_file(file);
  for (const auto& s : sets) cfg.set(s);
  if (!force_scenario.empty()) cfg.set("run.scenario=" + force_scenario);
  const std::string scenario = cfg.get_string("run.scenario", "pack");
  const auto& reg = scenario_registry();
  const auto it = reg.find(scenario);
  if (it == reg.end()) {
    std::string names;
    for (const auto& [k, v] : reg) names += (names.empty() ? "" : ", ") + k;
    throw ConfigError(
        fmt::format("{}: key 'run.scenario': unknown scenario '{}' (known: {})", cfg.source(), scenario, names));
  }
  if (!restart.empty() && !it->second.restartable)
    throw ConfigError(fmt::format("--restart: scenario '{}' cannot continue from a checkpoint", scenario));
  std::string out = cfg.get_string("run.output", "out/" + scenario);
  if (!output_override.empty()) out = output_override;
  const auto seed = static_cast<std::uint64_t>(cfg.get_int("run.seed", 1, Range::non_negative()));
  make_output_dir(comm, out);
  RunContext ctx{comm, cfg, out, seed, command_line, restart};
  // Only a scenario that checkpoints can turn SIGTERM / SIGINT into "write and stop"; any
  // other keeps the default action, so a batch system's first SIGTERM ends it at once.
  if (it->second.restartable) install_stop_signal_handlers();
  return it->second.run(ctx);
}

}  // namespace

// `rockdem info FILE.h5`: what a checkpoint holds, after checking every dataset's checksum.
int info_command(const Comm& comm, const std::string& path, bool verify) {
  const CheckpointSummary s = read_checkpoint_summary(comm, path, verify);
  if (!comm.root()) return 0;
  std::string out = fmt::format("rockdem checkpoint {} ({:.3f} MB, layout version {})\n", s.path, s.file_bytes / 1e6,
                                s.layout_version);
  out += fmt::format("  written by rockdem {} (git {}) on {} ranks, {}\n", s.code_version, s.git_revision, s.ranks,
                     s.created);
  out += fmt::format("  scenario {}: step {}, time {:.9g} s, dt {:.6g} s, seed {}\n", s.scenario, s.step, s.time, s.dt,
                     s.seed);
  out += fmt::format("  particles {}, contacts {}, bonds {}, walls {}\n", s.particles, s.contacts, s.bonds,
                     s.walls.size());
  std::string state;
  for (const auto& [k, v] : s.state.values) state += fmt::format("{}{} = {:.10g}", state.empty() ? "" : ", ", k, v);
  out += fmt::format("  scenario state: {}\n", state.empty() ? "(none)" : state);
  if (!s.journal.empty()) {
    // Multi-stage scenarios (scenarios/blocks/stage_log.hpp): what is done, what is running.
    const auto j = nlohmann::json::parse(s.journal, nullptr, false);
    if (!j.is_discarded() && j.contains("current")) {
      std::string done;
      const auto finished = j.value("finished", nlohmann::json::object());
      for (const auto& [k, v] : finished.items()) done += (done.empty() ? "" : ", ") + k;
      out += fmt::format("  stage in progress: {}; finished: {}\n", j["current"].value("stage", std::string("?")),
                         done.empty() ? "(none)" : done);
    }
  }
  out += "  walls:\n";
  for (const auto& w : s.walls) out += fmt::format("    {}\n", w);
  out += fmt::format("  datasets ({}):\n", s.verified ? "every checksum verified" : "checksums not verified");
  for (const auto& d : s.datasets) {
    std::string dims = d.dims.empty() ? "scalar" : fmt::format("{}", fmt::join(d.dims, " x "));
    out += fmt::format("    {:<30} {:<8} {:<14} crc32 {:08x}  offset {}\n", d.name, d.type, dims, d.crc, d.offset);
  }
  out += "  configuration (resolved):\n";
  std::string line;
  std::istringstream cfg(s.config_toml);
  while (std::getline(cfg, line)) out += "    " + line + "\n";
  std::cout << out << std::flush;
  return 0;
}

int main(int argc, char** argv) {
  // Large arrays (lists, history, halo buffers) are rebuilt on every neighbour build. With
  // glibc's adaptive mmap threshold the freed blocks stay in the heap and fragment it, so
  // the resident size grew by ~30 % per rebuild; a fixed threshold keeps every large block
  // in its own mapping, returned to the system when freed.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  MPI_Init(&argc, &argv);
  const Comm comm = Comm::world();
  log::set_rank(comm.rank);
  std::string command_line;
  for (int k = 0; k < argc; ++k) command_line += (k ? " " : "") + std::string(argv[k]);

  CLI::App app{
      fmt::format("rockdem {} - MPI-parallel bonded-particle DEM for thermo-mechanical rock cutting", kVersion)};
  app.set_version_flag("--version", fmt::format("rockdem {} ({})", kVersion, kGitRevision));
  app.require_subcommand(1);
  auto* run = app.add_subcommand("run", fmt::format("Run a scenario described by a TOML file (default: the embedded "
                                                    "main job, a small hot cut: {})",
                                                    kDefaultConfigName));
  std::string file, output;
  std::vector<std::string> sets;
  bool quiet = false;
  run->add_option("file", file, "Scenario file (TOML)")->check(CLI::ExistingFile);
  run->add_option("--set", sets, "Override a key: --set pack.porosity=0.38 (repeatable)");
  run->add_option("--output,-o", output, "Output folder (overrides run.output)");
  run->add_flag("--quiet,-q", quiet, "Only warnings and errors");
  std::string restart;
  run->add_option("--restart", restart,
                  "Continue from a checkpoint: 'latest' (the newest in checkpoint.dir) or a checkpoint file; "
                  "the configuration may differ only in run.output, output.*, checkpoint.* and the step limits");
  auto* info_cmd = app.add_subcommand("info",
                                      "Print what a checkpoint file holds (step, time, counts, walls, "
                                      "configuration) after checking its checksums");
  std::string info_file;
  bool no_verify = false;
  info_cmd->add_option("file", info_file, "Checkpoint file (.h5)")->required();
  info_cmd->add_flag("--no-verify", no_verify, "Skip reading every dataset to check its checksum");
  auto* cal = app.add_subcommand("calibrate",
                                 "Search micro-parameters that reproduce macro targets ([calibrate] "
                                 "table: E, UCS, friction_angle, poisson, tolerance) with compression "
                                 "tests; exit code 3 if not converged");
  std::string cal_file;
  cal->add_option("file", cal_file, "Scenario file (TOML) of a compression lab")->required()->check(CLI::ExistingFile);
  cal->add_option("--set", sets, "Override a key (repeatable)");
  cal->add_option("--output,-o", output, "Output folder (overrides run.output)");
  cal->add_flag("--quiet,-q", quiet, "Only warnings and errors");
  std::string cal_restart;
  cal->add_option("--restart", cal_restart,
                  "Continue a stopped calibration from a checkpoint: 'latest' (newest in checkpoint.dir) or a file");
  auto* gap = app.add_subcommand("gap",
                                 "Sim-to-real gap diagnosis: run the model named by gap.model on the test matrix of "
                                 "the lab data file gap.lab over packing seeds and report where it misses the lab "
                                 "(docs/gap.md); exit code 1 if a case failed");
  std::string gap_file;
  gap->add_option("file", gap_file, "Gap file (TOML) with a [gap] table")->required()->check(CLI::ExistingFile);
  gap->add_option("--set", sets, "Override a key (repeatable)");
  gap->add_option("--output,-o", output, "Output folder (overrides run.output)");
  gap->add_flag("--quiet,-q", quiet, "Only warnings and errors");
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
    } else if (info_cmd->parsed()) {
      rc = info_command(comm, info_file, !no_verify);
    } else if (run->parsed()) {
      rc = run_command(comm, file, sets, output, command_line, restart);
    } else if (cal->parsed()) {
      rc = run_command(comm, cal_file, sets, output, command_line, cal_restart, "calibrate");
    } else if (gap->parsed()) {
      rc = run_command(comm, gap_file, sets, output, command_line, {}, "gap");
    }
  } catch (const RunStopped& e) {
    // Thrown on every rank at the same step, after the stop checkpoint was written.
    log::info("{}", e.what());
    log::info("continue with: rockdem run <the same file> --restart latest   (exit code {})", kExitStopped);
    rc = kExitStopped;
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
