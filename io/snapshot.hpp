#pragma once
// Particle snapshots for visualisation: one parallel HDF5 file per output step plus an
// XDMF index (<base>.xdmf) that ParaView opens as a time series.
//
// Each .h5 file holds global arrays of the owned particles of all ranks, rank r's block at
// the exclusive scan of the owned counts: /position, /velocity, /angular_velocity (N x 3
// double), /radius, /temperature (N double), /gid (N int64), /rank (N int32, the owner, to
// show the decomposition), and root attributes time, step, count and rockdem_version.
// Row order follows the decomposition, not the gid: readers match particles by /gid.
//
// hdf5.h stays out of this header so only io/ depends on HDF5's headers.
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "parallel/comm.hpp"

namespace rockdem {

struct SnapshotSeries {
  // dir: output folder (rank 0 creates it if missing); base: file stem, e.g. "particles".
  SnapshotSeries(std::string dir, std::string base);

  // Collective. Writes <dir>/<base>_<step, 8 digits>.h5 with the first p.n_owned particles
  // of every rank, then rank 0 rewrites <dir>/<base>.xdmf listing every snapshot written so
  // far. Returns the path of the .h5 file. Throws std::runtime_error on every rank if any
  // rank failed, so callers never continue with ranks out of step.
  std::string write(const Comm& comm, const ParticleStore& p, long step, double time);

  // Collective. A restart from a checkpoint at `after_step`: takes over the snapshots an
  // existing <base>.xdmf lists up to that step (their .h5 files stay), so the index goes on
  // where the checkpoint left it; the later ones belong to the abandoned continuation. No
  // index: nothing to take over.
  void resume(const Comm& comm, long after_step);

  // One snapshot as the XDMF index lists it.
  struct Entry {
    long step;
    double time;
    long count;        // particles, all ranks
    std::string file;  // relative to the folder, so the folder can be moved
  };

  std::string xdmf_path() const;
  // Snapshots written so far (the same on every rank).
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::string dir_;
  std::string base_;
  std::vector<Entry> entries_;  // kept on every rank; only rank 0 writes the XDMF
};

}  // namespace rockdem
