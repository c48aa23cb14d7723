// write_checkpoint: the safe-write protocol around the datasets. The state goes to PATH.tmp,
// which is closed, re-opened and checked against its checksums, flushed to disk and only
// then renamed over PATH (and the folder flushed), so a crash, a kill or a full disk during
// a write never touches an existing checkpoint. Errors on any rank stop every rank.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "io/checkpoint/internal.hpp"
#include "io/checkpoint/reader.hpp"

namespace rockdem {

namespace fs = std::filesystem;
using namespace ckpt;  // the internals shared by io/checkpoint/*.cpp

namespace {

// The test hook ROCKDEM_TEST_KILL_DURING_CHECKPOINT=K: true during this process's K-th write.
bool kill_requested() {
  static int writes = 0;  // this process's writes
  ++writes;
  const char* hook = std::getenv("ROCKDEM_TEST_KILL_DURING_CHECKPOINT");
  return hook && std::atoi(hook) == writes;
}

// Collective: re-open the closed file and check every dataset against its checksum; a file
// that fails is removed.
void verify_written(const Comm& c, const std::string& tmp, const std::string& path) {
  try {
    Reader r(c, tmp);
    for (const char* g : kGroups)
      for (const std::string& m : r.members(g)) r.verify(std::string(g) + "/" + m);
  } catch (const CheckpointError& ex) {
    if (c.root()) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
    throw std::runtime_error(fmt::format("checkpoint {}: verification after writing failed: {}", path, ex.what()));
  }
}

// Rank 0: durable, then atomically in place. Returns the file size.
std::uint64_t move_into_place(const std::string& tmp, const std::string& path, bool fsync) {
  if (fsync) {
    const int fd = ::open(tmp.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
      if (fd >= 0) ::close(fd);
      throw std::runtime_error(fmt::format("checkpoint {}: fsync of {} failed: {}", path, tmp, std::strerror(errno)));
    }
    ::close(fd);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("checkpoint {}: renaming {} failed: {}", path, tmp, ec.message()));
  if (fsync) {
    // The rename is only durable once the folder's entry is.
    const std::string dir = fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
  return fs::file_size(path);
}

}  // namespace

CheckpointWriteReport write_checkpoint(Engine& e, const CheckpointMeta& meta, const std::string& path, bool fsync) {
  const bool kill = kill_requested();
  const Comm& c = e.comm();
  CheckpointWriteReport rep;
  rep.path = path;
  const auto t0 = Clock::now();
  const std::string tmp = path + ".tmp";
  if (c.root()) {
    std::error_code ec;
    fs::remove(tmp, ec);  // a stale one from a killed run
  }

  const ContactHistory hist = e.current_history();
  const GidBlock blk = by_gid(c, e.particles(), hist);
  rep.gather_seconds = seconds_since(t0);

  auto t = Clock::now();
  run_agreed(c, [&] {
    h5::QuietErrors quiet;
    write_state(e, meta, blk, tmp, kill);
  });
  rep.write_seconds = seconds_since(t);

  t = Clock::now();
  verify_written(c, tmp, path);
  rep.verify_seconds = seconds_since(t);

  t = Clock::now();
  run_agreed_on_root(c, [&] { rep.bytes = move_into_place(tmp, path, fsync); });
  MPI_Bcast(&rep.bytes, 1, MPI_UINT64_T, 0, c.comm);
  rep.sync_seconds = seconds_since(t);
  rep.seconds = seconds_since(t0);
  // The restart rebuilds on its first step; so must this run, to continue identically.
  e.request_rebuild();
  return rep;
}

}  // namespace rockdem
