#pragma once
// Mesh walls for ParaView: one VTK XML PolyData file (.vtp) per output step with the
// triangles at the wall's pose of that moment (world coordinates) and the wall's velocity
// at every vertex, plus a collection file <base>.pvd listing them with their times. Opened
// beside the particle snapshots' .xdmf, the cutter moves with the rock on the same clock.
//
// The .vtp holds raw little-endian binary in an appended block (header_type UInt64):
// Points (Float64 x 3), Polys connectivity and offsets (Int64) and PointData "velocity".
#include <string>
#include <vector>

#include "core/mesh_wall.hpp"
#include "parallel/comm.hpp"

namespace rockdem {

// Writes `m` at its current pose to `path` (.vtp). Throws std::runtime_error naming the file.
void write_mesh_vtp(const std::string& path, const MeshWall& m);

struct MeshSeries {
  // dir: output folder (created if missing); base: file stem, e.g. "cutter".
  MeshSeries(std::string dir, std::string base);

  // Collective (rank 0 writes; a failure throws on every rank): <dir>/<base>_<step, 8
  // digits>.vtp, then <dir>/<base>.pvd rewritten with every step written so far. Returns the
  // .vtp path.
  std::string write(const Comm& comm, const MeshWall& m, long step, double time);
  // A restart from a checkpoint at `after_step`: takes over the entries an existing <base>.pvd
  // lists up to that step (their .vtp files stay). Only rank 0 reads and writes the .pvd.
  void resume(const Comm& comm, long after_step);
  std::string pvd_path() const;

 private:
  std::string dir_, base_;
  struct Entry {
    long step;
    double time;
    std::string file;  // relative to dir_
  };
  std::vector<Entry> entries_;
};

}  // namespace rockdem
