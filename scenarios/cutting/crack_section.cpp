#include "scenarios/cutting/crack_section.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace rockdem {

std::vector<CrackPoint> crack_points_since(const CsvTable& cracks, double t0) {
  const std::size_t time = cracks.column("time"), x = cracks.column("x"), y = cracks.column("y"),
                    z = cracks.column("z"), mode = cracks.column("mode");
  std::vector<CrackPoint> out;
  for (const auto& r : cracks.rows)
    if (r[time] >= t0) out.push_back({Vec3(r[x], r[y], r[z]), static_cast<int>(std::lround(r[mode]))});
  return out;
}

namespace {

class DepthSet {
 public:
  void add(double depth, int mode) {
    depths_.push_back(std::max(0.0, depth));
    (mode == 1 ? tension_ : shear_) += 1;
  }
  CrackDepth summary() {
    CrackDepth d;
    d.breaks = static_cast<long>(depths_.size());
    d.tension = tension_;
    d.shear = shear_;
    if (depths_.empty()) return d;
    std::sort(depths_.begin(), depths_.end());
    d.max_depth = depths_.back();
    // The nearest-rank 90th percentile: the smallest depth with 90 % of the breaks at or above it.
    const auto rank = static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(depths_.size())));
    d.p90_depth = depths_[std::max<std::size_t>(rank, 1) - 1];
    double sum = 0.0;
    for (double v : depths_) sum += v;
    d.mean_depth = sum / static_cast<double>(depths_.size());
    return d;
  }

 private:
  std::vector<double> depths_;
  long tension_ = 0, shear_ = 0;
};

bool in_ridge(double y, const CrackSectionSettings& s) {
  for (std::size_t k = 0; k + 1 < s.track_y.size(); ++k)
    if (y > s.track_y[k] + 0.5 * s.tip_width && y < s.track_y[k + 1] - 0.5 * s.tip_width) return true;
  return false;
}

Json depth_json(const CrackDepth& d) {
  return {{"breaks", d.breaks},         {"tension", d.tension},       {"shear", d.shear},
          {"max_depth_m", d.max_depth}, {"p90_depth_m", d.p90_depth}, {"mean_depth_m", d.mean_depth}};
}

}  // namespace

CrackSection crack_section(std::span<const CrackPoint> breaks, const CrackSectionSettings& s) {
  std::vector<DepthSet> cutters(s.track_y.size());
  DepthSet ridge;
  CrackSection c;
  // A width that is a whole number of strips makes that many, whatever its last bit.
  const long strips = s.strip > 0.0 ? std::max(1L, std::lround(std::ceil((s.y_to - s.y_from) / s.strip - 1e-9))) : 0;
  c.strip_breaks.assign(static_cast<std::size_t>(strips), 0);
  c.strip_deepest.assign(static_cast<std::size_t>(strips), 0.0);
  for (long k = 0; k < strips; ++k) c.strip_y.push_back(s.y_from + (static_cast<double>(k) + 0.5) * s.strip);
  for (const CrackPoint& b : breaks) {
    if (b.x.x() < s.x_from || b.x.x() > s.x_to) continue;
    const double depth = s.surface - b.x.z();
    for (std::size_t k = 0; k < s.track_y.size(); ++k)
      if (std::abs(b.x.y() - s.track_y[k]) <= 0.5 * s.spacing) cutters[k].add(depth, b.mode);
    if (in_ridge(b.x.y(), s)) ridge.add(depth, b.mode);
    if (strips > 0) {
      const long k = std::clamp(static_cast<long>(std::floor((b.x.y() - s.y_from) / s.strip)), 0L, strips - 1);
      c.strip_breaks[k] += 1;
      c.strip_deepest[k] = std::max(c.strip_deepest[k], std::max(0.0, depth));
    }
  }
  for (DepthSet& d : cutters) c.cutters.push_back(d.summary());
  c.ridge = ridge.summary();
  return c;
}

Json crack_section_json(const CrackSection& c, const CrackSectionSettings& s) {
  Json per = Json::array();
  for (const CrackDepth& d : c.cutters) per.push_back(depth_json(d));
  return {{"x_band_m", {s.x_from, s.x_to}},
          {"surface_m", s.surface},
          {"cutters", per},
          {"ridge", depth_json(c.ridge)},
          {"strip_width_m", s.strip},
          {"strip_y_m", c.strip_y},
          {"strip_breaks", c.strip_breaks},
          {"strip_deepest_m", c.strip_deepest}};
}

std::string crack_section_markdown(const CrackSection& c) {
  std::string t =
      "| zone | breaks (tension / shear) | deepest (mm) | 90 % above (mm) | mean depth (mm) |\n|---|---|---|---|---|\n";
  auto line = [&](const std::string& name, const CrackDepth& d) {
    t += fmt::format("| {} | {} ({} / {}) | {:.3g} | {:.3g} | {:.3g} |\n", name, d.breaks, d.tension, d.shear,
                     d.max_depth * 1e3, d.p90_depth * 1e3, d.mean_depth * 1e3);
  };
  for (std::size_t k = 0; k < c.cutters.size(); ++k) line(fmt::format("cutter {} (within S/2)", k), c.cutters[k]);
  if (c.cutters.size() > 1) line("ridge between the tips", c.ridge);
  return t;
}

}  // namespace rockdem
