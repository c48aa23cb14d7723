#include "io/packing_io.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace rockdem {

namespace {
// Gather (gid, x, y, z, r) of owned particles on rank 0, sorted by gid.
std::vector<std::array<double, 5>> gather(const Comm& comm, const ParticleStore& p) {
  std::vector<double> mine;
  mine.reserve(p.n_owned * 5);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    mine.push_back(static_cast<double>(p.gid[i]));
    mine.push_back(p.x[i].x());
    mine.push_back(p.x[i].y());
    mine.push_back(p.x[i].z());
    mine.push_back(p.r[i]);
  }
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(comm.size), displs(comm.size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm.comm);
  int total = 0;
  for (int r = 0; r < comm.size; ++r) {
    displs[r] = total;
    total += counts[r];
  }
  std::vector<double> all(comm.root() ? total : 0);
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm.comm);
  std::vector<std::array<double, 5>> rows(all.size() / 5);
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (int c = 0; c < 5; ++c) rows[k][c] = all[5 * k + c];
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
  return rows;
}
}  // namespace

void write_packing(const Comm& comm, const ParticleStore& p, const std::string& path) {
  const auto rows = gather(comm, p);
  if (!comm.root()) return;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open for writing", path));
  std::fputs("# rockdem packing: gid x y z r [m]\n", f);
  for (const auto& r : rows)
    std::fputs(fmt::format("{:.0f} {:.17g} {:.17g} {:.17g} {:.17g}\n", r[0], r[1], r[2], r[3], r[4]).c_str(), f);
  std::fclose(f);
}

long read_packing(const Comm& comm, ParticleStore& p, const std::string& path, double density) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the packing file", path));
  std::string line;
  long count = 0, lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    long gid;
    double x, y, z, r;
    if (!(ss >> gid >> x >> y >> z >> r) || r <= 0.0)
      throw std::runtime_error(fmt::format("{}:{}: expected 'gid x y z r' with r > 0", path, lineno));
    ++count;
    if (gid % comm.size == comm.rank) p.add_owned(gid, Vec3(x, y, z), r, density);
  }
  return count;
}

void write_lammps_data(const Comm& comm, const ParticleStore& p, const std::string& path, double density,
                       const double lo[3], const double hi[3]) {
  const auto rows = gather(comm, p);
  if (!comm.root()) return;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open for writing", path));
  std::fputs(
      fmt::format("rockdem packing ({} spheres)\n\n{} atoms\n1 atom types\n\n", rows.size(), rows.size()).c_str(), f);
  const char* ax[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d)
    std::fputs(fmt::format("{:.17g} {:.17g} {}lo {}hi\n", lo[d], hi[d], ax[d], ax[d]).c_str(), f);
  std::fputs("\nAtoms # sphere\n\n", f);
  for (const auto& r : rows)
    std::fputs(fmt::format("{:.0f} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", r[0] + 1, 2 * r[4], density, r[1],
                           r[2], r[3])
                   .c_str(),
               f);
  std::fclose(f);
}

}  // namespace rockdem
