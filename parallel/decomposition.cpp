#include "parallel/decomposition.hpp"

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace rockdem {

void Decomposition::setup(const Box& box, double min_cell, const Comm& comm) {
  box_ = box;
  h_ = min_cell;
  // Keep the graph below ~2M cells: grow cells if the box is huge compared to the halo.
  for (;;) {
    long total = 1;
    for (int d = 0; d < 3; ++d) {
      dims_[d] = std::max(1, static_cast<int>(std::floor((box.hi[d] - box.lo[d]) / h_)));
      total *= dims_[d];
    }
    if (total <= 2'000'000) break;
    h_ *= 1.25;
  }
  owner_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], 0);
  partition({}, comm);
}

int Decomposition::cell_of(const Vec3& x) const {
  int c[3];
  for (int d = 0; d < 3; ++d) {
    // Cells span the box exactly; particles outside are clamped to the edge cells.
    const double w = (box_.hi[d] - box_.lo[d]) / dims_[d];
    c[d] = std::clamp(static_cast<int>(std::floor((x[d] - box_.lo[d]) / w)), 0, dims_[d] - 1);
  }
  return (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
}

double Decomposition::distance2_to_cell(const Vec3& x, int cell) const {
  const int cx = cell % dims_[0];
  const int cy = (cell / dims_[0]) % dims_[1];
  const int cz = cell / (dims_[0] * dims_[1]);
  const int c[3] = {cx, cy, cz};
  double d2 = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double w = (box_.hi[d] - box_.lo[d]) / dims_[d];
    // Edge cells extend to infinity, matching the clamping in cell_of().
    const double lo = (c[d] == 0) ? -1e300 : box_.lo[d] + c[d] * w;
    const double hi = (c[d] == dims_[d] - 1) ? 1e300 : box_.lo[d] + (c[d] + 1) * w;
    const double e = x[d] < lo ? lo - x[d] : (x[d] > hi ? x[d] - hi : 0.0);
    d2 += e * e;
  }
  return d2;
}

void Decomposition::partition(const std::vector<double>& weights, const Comm& comm) {
  idx_t n = static_cast<idx_t>(owner_.size());
  idx_t nparts = comm.size;
  parts_used_ = 1;
  if (nparts > 1) {
    if (comm.root()) {
      std::vector<idx_t> xadj(n + 1, 0), adj;
      adj.reserve(static_cast<std::size_t>(n) * 6);
      for (int z = 0; z < dims_[2]; ++z)
        for (int y = 0; y < dims_[1]; ++y)
          for (int x = 0; x < dims_[0]; ++x) {
            const idx_t c = (z * dims_[1] + y) * dims_[0] + x;
            const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                                  {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
            for (const auto& q : nb) {
              if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= dims_[0] || q[1] >= dims_[1] || q[2] >= dims_[2])
                continue;
              adj.push_back((q[2] * dims_[1] + q[1]) * dims_[0] + q[0]);
            }
            xadj[c + 1] = static_cast<idx_t>(adj.size());
          }
      // Integer vertex weights; empty cells weigh 1 so they are spread evenly too.
      std::vector<idx_t> vwgt(n, 1);
      if (!weights.empty())
        for (idx_t c = 0; c < n; ++c) vwgt[c] = 1 + static_cast<idx_t>(std::lround(100.0 * weights[c]));
      std::vector<idx_t> part(n, 0);
      idx_t ncon = 1, objval = 0;
      idx_t options[METIS_NOPTIONS];
      METIS_SetDefaultOptions(options);
      options[METIS_OPTION_SEED] = 12345;  // deterministic partitions
      if (n <= nparts) {
        for (idx_t c = 0; c < n; ++c) part[c] = c % nparts;
      } else {
        const int rc = METIS_PartGraphKway(&n, &ncon, xadj.data(), adj.data(), vwgt.data(), nullptr, nullptr, &nparts,
                                           nullptr, nullptr, options, &objval, part.data());
        if (rc != METIS_OK) throw std::runtime_error(fmt::format("METIS_PartGraphKway failed ({})", rc));
      }
      for (idx_t c = 0; c < n; ++c) owner_[c] = static_cast<int>(part[c]);
    }
    MPI_Bcast(owner_.data(), static_cast<int>(n), MPI_INT, 0, comm.comm);
    std::set<int> used(owner_.begin(), owner_.end());
    parts_used_ = static_cast<int>(used.size());
  } else {
    std::fill(owner_.begin(), owner_.end(), 0);
  }
  build_neighbor_info(comm);
}

bool Decomposition::set_owner_map(const std::vector<int>& owners, const Comm& comm) {
  if (owners.size() != owner_.size()) return false;
  for (int o : owners)
    if (o < 0 || o >= comm.size) return false;
  owner_ = owners;
  std::set<int> used(owner_.begin(), owner_.end());
  parts_used_ = static_cast<int>(used.size());
  build_neighbor_info(comm);
  return true;
}

void Decomposition::build_neighbor_info(const Comm& comm) {
  const int n = num_cells();
  remote_start_.assign(n + 1, 0);
  remote_.clear();
  std::set<int> nbr;
  for (int z = 0; z < dims_[2]; ++z)
    for (int y = 0; y < dims_[1]; ++y)
      for (int x = 0; x < dims_[0]; ++x) {
        const int c = (z * dims_[1] + y) * dims_[0] + x;
        std::set<int> here;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int qx = x + dx, qy = y + dy, qz = z + dz;
              if (qx < 0 || qy < 0 || qz < 0 || qx >= dims_[0] || qy >= dims_[1] || qz >= dims_[2]) continue;
              const int o = owner_[(qz * dims_[1] + qy) * dims_[0] + qx];
              if (o != owner_[c]) here.insert(o);
            }
        remote_.insert(remote_.end(), here.begin(), here.end());
        remote_start_[c + 1] = static_cast<int>(remote_.size());
        if (owner_[c] == comm.rank) nbr.insert(here.begin(), here.end());
      }
  neighbor_ranks_.assign(nbr.begin(), nbr.end());
}

std::vector<double> Decomposition::count_weights(const std::vector<Vec3>& owned_x, std::size_t n,
                                                 const Comm& comm) const {
  std::vector<double> w(owner_.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) w[cell_of(owned_x[i])] += 1.0;
  comm.sum_in_place(w);
  return w;
}

}  // namespace rockdem
