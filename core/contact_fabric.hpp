#pragma once
// Contact-force fabric: how the compressive contact forces of a packing are oriented (the
// study's rose diagrams, Pan et al. 2024 Figs. 16-17; physics.md §12.6).
//
// Each contact contributes its unit normal n and its compressive normal force f > 0 (the
// linear part plus the bond part, compression positive; contacts in net tension are counted
// apart). Two summaries:
//   - the force-weighted fabric tensor F = sum f n n^T / sum f (trace 1; 1/3 I for an
//     isotropic packing), with its principal values and the anisotropy F1 - F3;
//   - a rose diagram in each coordinate plane (xz along a track in x, yz across it, xy the
//     horizontal): the angle of n's projection into the plane, folded to [0, 180) degrees
//     (n and -n are one contact), binned, each contact weighted by f |n_p|^2, |n_p| the length
//     of the projection. With that weight the rose is the tensor seen in the plane: summed over
//     a plane's bins, w cos^2(angle) and w sin^2(angle) are its two diagonal components of
//     sum f n n^T, so a contact normal to a plane adds nothing to its rose.
// Rank-local: sums() lets a caller add the accumulators of all ranks (Comm::sum_in_place).
#include <array>
#include <vector>

#include "core/contact_lists.hpp"
#include "core/particles.hpp"
#include "core/vec.hpp"

namespace rockdem {

enum class FabricPlane { kXZ = 0, kYZ = 1, kXY = 2 };
const char* fabric_plane_name(FabricPlane p);

class ContactFabric {
 public:
  explicit ContactFabric(int bins = 18);
  int bins() const { return bins_; }
  double bin_width_deg() const { return 180.0 / bins_; }
  // One contact: n its normal (any length > 0), f its normal force, compression positive.
  void add(const Vec3& n, double f);
  // The accumulator as one vector of sums (count, tension count, force sum, tensor,
  // roses), to be summed over ranks and set back.
  std::vector<double>& sums() { return s_; }
  const std::vector<double>& sums() const { return s_; }

  long compressive() const;                 // contacts with f > 0
  long tensile() const;                     // contacts with f < 0
  double force_sum() const;                 // sum of f over the compressive ones [N]
  double mean_force() const;                // [N]
  Eigen::Matrix3d tensor() const;           // sum f n n^T / sum f (zero without contacts)
  std::array<double, 3> principal() const;  // F1 >= F2 >= F3
  Vec3 major_direction() const;             // unit eigenvector of F1 (sign: z >= 0)
  double anisotropy() const;                // F1 - F3
  // Rose of plane p: the summed weight f |n_p|^2 and the count of bin b [deg from the plane's
  // first axis (x, y, x) towards its second (z, z, y)].
  double rose_weight(FabricPlane p, int b) const;
  long rose_count(FabricPlane p, int b) const;

 private:
  std::size_t rose_index(FabricPlane p, int b) const;
  int bins_;
  std::vector<double> s_;
};

// The ball-ball contacts of the owned pairs (each pair once on its owning rank) whose
// midpoint lies in [lo, hi]: touching contacts and intact bonds, with the normal from ball i
// to ball j and the force state.fn plus the bond's fn.
void add_pair_contacts(ContactFabric& f, const ParticleStore& p, const PairList& pairs, const Vec3& lo, const Vec3& hi);

}  // namespace rockdem
