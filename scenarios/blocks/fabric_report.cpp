#include "scenarios/blocks/fabric_report.hpp"

namespace rockdem {

ContactFabric global_contact_fabric(const Engine& e, const Vec3& lo, const Vec3& hi, int bins) {
  ContactFabric f(bins);
  add_pair_contacts(f, e.particles(), e.pairs(), lo, hi);
  e.comm().sum_in_place(f.sums());
  return f;
}

Json contact_fabric_json(const ContactFabric& f) {
  const auto p = f.principal();
  const Vec3 d = f.major_direction();
  const Eigen::Matrix3d t = f.tensor();
  Json roses = Json::object();
  for (FabricPlane pl : {FabricPlane::kXZ, FabricPlane::kYZ, FabricPlane::kXY}) {
    // The rose's major axis: the bin of largest weight, its centre angle [deg].
    int best = 0;
    for (int b = 1; b < f.bins(); ++b)
      if (f.rose_weight(pl, b) > f.rose_weight(pl, best)) best = b;
    roses[fabric_plane_name(pl)] = {{"major_bin_deg", (best + 0.5) * f.bin_width_deg()}};
  }
  return {{"compressive_contacts", f.compressive()},
          {"tensile_contacts", f.tensile()},
          {"mean_force_N", f.mean_force()},
          {"tensor", {{t(0, 0), t(0, 1), t(0, 2)}, {t(1, 0), t(1, 1), t(1, 2)}, {t(2, 0), t(2, 1), t(2, 2)}}},
          {"principal", {p[0], p[1], p[2]}},
          {"major_direction", {d.x(), d.y(), d.z()}},
          {"anisotropy", f.anisotropy()},
          {"bin_width_deg", f.bin_width_deg()},
          {"roses", roses}};
}

std::vector<std::string> fabric_columns() {
  return {"plane", "angle_from_deg", "angle_to_deg", "contacts", "weight_N"};
}

void write_fabric_rows(const ContactFabric& f, CsvWriter& out) {
  for (FabricPlane pl : {FabricPlane::kXZ, FabricPlane::kYZ, FabricPlane::kXY})
    for (int b = 0; b < f.bins(); ++b)
      out.row({static_cast<double>(static_cast<int>(pl)), b * f.bin_width_deg(), (b + 1) * f.bin_width_deg(),
               static_cast<double>(f.rose_count(pl, b)), f.rose_weight(pl, b)});
}

}  // namespace rockdem
