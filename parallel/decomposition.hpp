#pragma once
// Domain decomposition: the simulation box is cut into cells no smaller than the halo
// width (2 r_max + skin); METIS (k-way) partitions the 6-neighbour cell graph,
// weighted by the work in each cell, into one part per rank. A rank owns the
// particles whose centre lies in its cells. Rank 0 runs METIS and broadcasts, so
// every rank holds the same cell -> owner map.
#include <array>
#include <vector>

#include "core/vec.hpp"
#include "parallel/comm.hpp"

namespace rockdem {

struct Box {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Ones();
};

class Decomposition {
 public:
  // Set up the cell grid over `box` with cells at least `min_cell` wide.
  void setup(const Box& box, double min_cell, const Comm& comm);
  // Partition with the given per-cell weights (same on all ranks); empty weights = uniform.
  void partition(const std::vector<double>& weights, const Comm& comm);

  int cell_of(const Vec3& x) const;
  int owner_of(const Vec3& x) const { return owner_[cell_of(x)]; }
  int owner(int cell) const { return owner_[cell]; }
  int num_cells() const { return static_cast<int>(owner_.size()); }
  const std::vector<int>& neighbor_ranks() const { return neighbor_ranks_; }
  // Ranks other than the owner that own a cell among the 26 neighbours of `cell`.
  std::span<const int> remote_neighbors(int cell) const {
    return {remote_.data() + remote_start_[cell], remote_.data() + remote_start_[cell + 1]};
  }
  // Squared distance from x to the axis-aligned box of the cell.
  double distance2_to_cell(const Vec3& x, int cell) const;
  std::array<int, 3> dims() const { return dims_; }
  double cell_size() const { return h_; }
  const Box& box() const { return box_; }
  // Particles per cell from rank-local positions, summed over ranks.
  std::vector<double> count_weights(const std::vector<Vec3>& owned_x, std::size_t n, const Comm& comm) const;
  int parts_used() const { return parts_used_; }
  // The cell -> rank map, for checkpoints; set_owner_map restores one saved with the same
  // grid and rank count (returns false, changing nothing, if it does not fit).
  const std::vector<int>& owner_map() const { return owner_; }
  bool set_owner_map(const std::vector<int>& owners, const Comm& comm);

 private:
  void build_neighbor_info(const Comm& comm);
  Box box_;
  double h_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> owner_;
  std::vector<int> remote_start_, remote_;
  std::vector<int> neighbor_ranks_;
  int parts_used_ = 1;
};

}  // namespace rockdem
