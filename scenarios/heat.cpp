// Scenarios `heat` and `hot_compression`: the study's thermal part (Pan et al. 2024,
// Appl. Sci. 14, 2258, sections 2.3 and 3: Figs. 7-10, Tables 3-5).
//
// `heat`: genesis of the bonded specimen (the Lab of scenarios/lab.cpp), the steady 1-D
// conduction test (effective conductivity of the pipe network, diffusion length over a
// cut), then heating from the walls to each of heat.temperatures_C in turn with the
// furnace protocol of scenarios/blocks/furnace.hpp, recording the temperature field (HDF5
// snapshots), bonds broken by thermal stress, contact counts and the largest contact force.
//
// `hot_compression`: for each temperature, the same bonded specimen heated to it, then the
// UCS and triaxial tests at test.confinements while hot (or, with heat.tested = "cooled",
// after cooling back to the start temperature by the same protocol), giving the study's
// Tables 3 (friction angle) and 4 (UCS) beside the lab values and the study's own PFC3D
// values: tables34.md, tables34.csv and the plot tables34.png.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "io/log.hpp"
#include "io/run_info.hpp"
#include "parallel/timing_report.hpp"
#include "scenarios/blocks/furnace.hpp"
#include "scenarios/blocks/lab.hpp"

namespace rockdem {

namespace {

constexpr double kZeroC = 273.15;

// Pan et al. (2024), Tables 3 and 4: lab and PFC3D values at 25, 300, 600, 900 C.
struct StudyRow {
  double t_c, phi_lab, phi_sim, ucs_lab, ucs_sim;
};
constexpr StudyRow kStudy[] = {{25, 52.14, 51.13, 58.72, 59.70},
                               {300, 52.69, 52.26, 57.30, 57.52},
                               {600, 51.34, 53.06, 53.56, 53.79},
                               {900, 49.84, 53.83, 46.09, 48.79}};
// Fig. 10: the largest contact force rises from 30.12 N to 70.69 N as the temperature
// rises, and the contact count first drops at 300 C.
constexpr double kStudyFmaxCold = 30.12, kStudyFmaxHot = 70.69;

const StudyRow* study_row(double t_c) {
  for (const StudyRow& r : kStudy)
    if (std::abs(r.t_c - t_c) < 0.5) return &r;
  return nullptr;
}

std::string rel(double x, double ref) { return fmt::format("{:+.1f} %", 100.0 * (x - ref) / ref); }

std::string resolution(const LabSetup& s, long particles) {
  const double r_mean = 0.5 * (s.spec.radius_min + s.spec.radius_max);
  return fmt::format("Specimen {:.0f} x {:.0f} mm ({}), {} particles of radii {:.3g}-{:.3g} mm: height / mean radius = "
                     "{:.0f} (the study's size rule asks L/R >= 125 for size-independent macro-properties; the "
                     "study's 50 x 100 mm specimen has L/R ~ 150).",
                     s.pack.size.x() * 1e3, s.pack.size.z() * 1e3,
                     s.pack.shape == Container::Shape::kCylinder ? "cylinder" : "box", particles,
                     s.spec.radius_min * 1e3, s.spec.radius_max * 1e3, s.pack.size.z() / r_mean);
}

const char* kTimeMapping =
    "Time mapping: the lab heats at 10 C/min and holds 4 h. Conduction is simulated in physical time (the walls "
    "follow the ramp, then hold; the thermal step is the stable explicit one, about a second), which is cheap. The "
    "mechanics cannot follow in real time (its step is ~1e6 times smaller), so the thermal strains are applied "
    "quasi-statically: each time heat.strain_fraction of the particles (1 %, at least one) have moved by "
    "heat.strain_increment since the last application, the strains are applied and the specimen relaxed to equilibrium (bonds checked every mechanical "
    "step). The hold ends when the heat flowing in from the walls has fallen to heat.settle_fraction of its peak "
    "(the specimen is then uniform) or after heat.hold_h.\n";

}  // namespace

int run_heat(RunContext& ctx) {
  Config& cfg = ctx.cfg;
  const LabSetup setup = read_lab_setup(cfg, ctx.seed);
  const HeatingSettings hs = read_heating_settings(cfg, setup.spec.temperature, false);
  const std::vector<double> temps = cfg.get_double_list("heat.temperatures_C", {300, 600, 900}, {-273.0, 3000.0});
  const bool measure_k = cfg.get_bool("heat.measure_conductivity", true);
  const double k_dt = cfg.get_double("heat.conductivity_dT", 20.0, Range::positive());
  const double cut = cfg.get_double("heat.cut_time", 0.1, Range::positive());
  cfg.check_unknown();
  write_run_info(ctx.comm, ctx.out, cfg, "heat", ctx.seed, ctx.command_line);
  Lab lab(ctx, setup);
  const LabOutcome bonded = lab.bond(setup.micro);
  Engine& e = lab.engine();
  const Container& box = lab.container();
  e.timers().reset();
  std::string k_md;
  ConductivityResult kc;
  if (measure_k) {
    kc = measure_conductivity(e, box, setup.spec.density, hs.start, k_dt, cut);
    k_md = conductivity_markdown(kc, e.settings().thermal.resistance);
    log::info("\n{}", k_md);
  }
  HeatingRecorder rec(ctx.out, ctx.comm);
  std::vector<HeatingOutcome> stages;
  {
    const GlobalStats g = e.stats();
    rec.broken_base[0] = g.broken_tension;
    rec.broken_base[1] = g.broken_shear;
  }
  {
    // The state before heating, as the first row.
    HeatingOutcome s0;
    const GlobalStats g = e.stats();
    const ThermalStats ts = e.thermal_stats();
    s0.target = hs.start;
    s0.t_min = ts.t_min;
    s0.t_mean = ts.t_mean;
    s0.t_max = ts.t_max;
    s0.contacts = g.contacts;
    s0.force_contacts = g.force_contacts;
    s0.bonds = g.bonds;
    s0.max_contact_force = max_contact_force(e);
    s0.mean_contact_force = g.force_contacts ? g.contact_force_sum / g.force_contacts : 0.0;
    const ContainerState cs = box.measure(e, 1.0);
    s0.wall_stress = cs.max_abs_stress();
    stages.push_back(s0);
  }
  for (double t_c : temps) {
    HeatingOutcome s = heat_specimen(e, box, t_c + kZeroC, hs, &rec);
    s.broken_tension += stages.back().broken_tension;  // cumulative over the stages
    s.broken_shear += stages.back().broken_shear;
    stages.push_back(s);
  }
  const std::string table = timing_report(e, e.step_index());
  if (ctx.comm.root()) {
    std::string md = "# Heating a bonded specimen from its walls\n\n" + resolution(setup, bonded.particles) + "\n\n";
    md += fmt::format("Walls {} during heating; thermal parameters: eta = {:.4g} K/(W m), c_v = {:.4g} J/(kg K), "
                      "alpha = alpha_b = {:.3g} 1/K (Pan et al. 2024, Table 5); thermal law '{}'.\n\n",
                      hs.servo_walls ? fmt::format("servo-controlled at {:.3g} Pa", hs.servo_stress)
                                     : std::string("fixed (constrained expansion)"),
                      e.settings().thermal.resistance, e.settings().thermal.specific_heat,
                      e.settings().thermal.expansion, e.settings().thermal_law.name);
    md += "| T (C) | heating time (h) | T min / mean / max (C) | touching contacts | force-carrying contacts | "
          "max contact force (N) | mean contact force (N) | intact bonds | broken so far, tension + shear | "
          "strain increments | particles > 1 K from the target | largest wall stress (MPa) |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const HeatingOutcome& s : stages)
      md += fmt::format("| {:.0f} | {:.3f} | {:.1f} / {:.1f} / {:.1f} | {} | {} | {:.4g} | {:.4g} | {} | {} + {} | {} | {} | "
                        "{:.4g} |\n",
                        s.target - kZeroC, s.time / 3600.0, s.t_min - kZeroC, s.t_mean - kZeroC, s.t_max - kZeroC,
                        s.contacts, s.force_contacts, s.max_contact_force, s.mean_contact_force, s.bonds,
                        s.broken_tension, s.broken_shear, s.strain_increments, s.unheated, s.wall_stress / 1e6);
    md += "\n(T min and mean include the particles without any pipe, which no conduction reaches.)\n";
    md += fmt::format("\nThe study (Fig. 10, 50 x 100 mm specimen, PFC3D): the largest contact force rises from {:.2f} N "
                      "to {:.2f} N ({:.2f}x) as the temperature rises, and the contact count first drops at 300 C. "
                      "rockdem here: {:.4g} N -> {:.4g} N ({:.2f}x).\n\n",
                      kStudyFmaxCold, kStudyFmaxHot, kStudyFmaxHot / kStudyFmaxCold, stages.front().max_contact_force,
                      stages.back().max_contact_force,
                      stages.back().max_contact_force / std::max(1e-300, stages.front().max_contact_force));
    md += kTimeMapping;
    if (!k_md.empty()) md += "\n" + k_md;
    write_text_atomic(ctx.out / "heating.md", md);
    log::info("\n{}", md);
    std::string js = fmt::format("{{\n  \"particles\": {},\n  \"bonds_installed\": {},\n  \"stages\": [\n", bonded.particles,
                                 bonded.bonds);
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const HeatingOutcome& s = stages[k];
      js += fmt::format("    {{\"T_C\": {:.6g}, \"time_s\": {:.6g}, \"T_min_K\": {:.6g}, \"T_mean_K\": {:.6g}, "
                        "\"T_max_K\": {:.6g}, \"contacts\": {}, \"force_contacts\": {}, \"max_contact_force_N\": {:.6g}, "
                        "\"mean_contact_force_N\": {:.6g}, \"bonds\": {}, \"broken_tension\": {}, \"broken_shear\": {}, "
                        "\"thermal_steps\": {}, \"strain_increments\": {}, \"mech_steps\": {}, \"unheated\": {}, "
                        "\"wall_stress_Pa\": {:.6g}}}{}\n",
                        s.target - kZeroC, s.time, s.t_min, s.t_mean, s.t_max, s.contacts, s.force_contacts,
                        s.max_contact_force, s.mean_contact_force, s.bonds, s.broken_tension, s.broken_shear,
                        s.thermal_steps, s.strain_increments, s.mech_steps, s.unheated, s.wall_stress,
                        k + 1 < stages.size() ? "," : "");
    }
    js += "  ]";
    if (measure_k)
      js += fmt::format(",\n  \"conductivity\": {{\"k_gradient\": {:.6g}, \"k_overall\": {:.6g}, \"k_network\": {:.6g}, "
                        "\"k_formula\": {:.6g}, \"q_W\": {:.6g}, \"coordination\": {:.6g}, \"porosity\": {:.6g}, "
                        "\"diffusivity\": {:.6g}, \"cut_time_s\": {:.6g}, \"diffusion_length_m\": {:.6g}, "
                        "\"tau_wall_s\": {:.6g}, \"heated_fraction\": {:.6g}, \"converged\": {}}}",
                        kc.k_gradient, kc.k_overall, kc.k_network, kc.k_formula, kc.q, kc.coordination, kc.porosity,
                        kc.diffusivity, kc.cut_time, kc.diffusion_length, kc.tau_wall, kc.heated_fraction,
                        kc.converged ? "true" : "false");
    js += fmt::format(",\n  \"wall_seconds\": {:.4g},\n  \"ranks\": {}\n}}\n", lab.elapsed(), ctx.comm.size);
    write_text_atomic(ctx.out / "summary.json", js);
    log::info("{}", table);
    write_text_atomic(ctx.out / "timing.txt", table);
    // Debian's interpreter, where python3-matplotlib installs; results do not depend on the plot.
    const std::string cmd = fmt::format("/usr/bin/python3 \"{}/tools/plot_heating.py\" \"{}\" > /dev/null 2>&1",
                                        ROCKDEM_SOURCE_DIR, ctx.out.string());
    if (std::system(cmd.c_str()) == 0) log::info("plot: {}", (ctx.out / "heating.png").string());
  }
  log::info("results in {}", ctx.out.string());
  return 0;
}

namespace {
// Tables 3 and 4 of the study beside rockdem's tests on heated specimens (markdown).
std::string tables34_markdown(const std::vector<double>& temps, const std::vector<LabOutcome>& res) {
  std::string t4 = "Table 4, UCS (MPa):\n\n| T (C) | lab | Pan et al. 2024 (PFC3D) | rockdem | rockdem vs lab | "
                   "rockdem / rockdem(first T) | lab / lab(25 C) | E (GPa) |\n|---|---|---|---|---|---|---|---|\n";
  std::string t3 = "Table 3, friction angle (deg):\n\n| T (C) | lab | Pan et al. 2024 (PFC3D) | rockdem | rockdem vs lab | "
                   "cohesion (MPa) |\n|---|---|---|---|---|---|\n";
  const LoadingResult* u0 = res.empty() ? nullptr : res.front().ucs();
  for (std::size_t k = 0; k < temps.size(); ++k) {
    const StudyRow* s = study_row(temps[k]);
    const LoadingResult* u = res[k].ucs();
    const double ucs = u ? u->elastic.peak / 1e6 : 0.0;
    const std::string lab_u = s ? fmt::format("{:.2f}", s->ucs_lab) : "-";
    const std::string sim_u = s ? fmt::format("{:.2f}", s->ucs_sim) : "-";
    t4 += fmt::format("| {:.0f} | {} | {} | {} | {} | {} | {} | {} |\n", temps[k], lab_u, sim_u,
                      u ? fmt::format("{:.2f}{}", ucs, u->peak_found ? "" : " (no peak)") : "-",
                      s && u ? rel(ucs, s->ucs_lab) : "-",
                      u && u0 ? fmt::format("{:.3f}", u->elastic.peak / u0->elastic.peak) : "-",
                      s ? fmt::format("{:.3f}", s->ucs_lab / kStudy[0].ucs_lab) : "-",
                      u ? fmt::format("{:.3f}", u->elastic.e_tangent / 1e9) : "-");
    const MohrCoulombFit& mc = res[k].mc;
    t3 += fmt::format("| {:.0f} | {} | {} | {} | {} | {} |\n", temps[k], s ? fmt::format("{:.2f}", s->phi_lab) : "-",
                      s ? fmt::format("{:.2f}", s->phi_sim) : "-",
                      mc.valid ? fmt::format("{:.2f}", mc.friction_angle_deg) : "-",
                      s && mc.valid ? rel(mc.friction_angle_deg, s->phi_lab) : "-",
                      mc.valid ? fmt::format("{:.2f}", mc.cohesion / 1e6) : "-");
  }
  return t4 + "\n" + t3;
}

// The same numbers as one CSV row per temperature, for tools/plot_tables34.py.
std::string tables34_csv(const std::vector<double>& temps, const std::vector<LabOutcome>& res, bool cooled) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string csv = "T_C,tested,ucs_lab,ucs_pan2024,ucs,phi_lab,phi_pan2024,phi,cohesion_MPa,E_GPa\n";
  for (std::size_t k = 0; k < temps.size(); ++k) {
    const StudyRow* s = study_row(temps[k]);
    const LoadingResult* u = res[k].ucs();
    const MohrCoulombFit& mc = res[k].mc;
    csv += fmt::format("{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", temps[k],
                       cooled ? "cooled" : "hot",
                       s ? s->ucs_lab : nan, s ? s->ucs_sim : nan, u ? u->elastic.peak / 1e6 : nan,
                       s ? s->phi_lab : nan, s ? s->phi_sim : nan, mc.valid ? mc.friction_angle_deg : nan,
                       mc.valid ? mc.cohesion / 1e6 : nan, u ? u->elastic.e_tangent / 1e9 : nan);
  }
  return csv;
}
}  // namespace

int run_hot_compression(RunContext& ctx) {
  Config& cfg = ctx.cfg;
  const LabSetup setup = read_lab_setup(cfg, ctx.seed);
  const HeatingSettings hs = read_heating_settings(cfg, setup.spec.temperature, true);
  const std::vector<double> temps = cfg.get_double_list("heat.temperatures_C", {25, 300, 600, 900}, {-273.0, 3000.0});
  // The study does not say whether its specimens were tested hot or after cooling: both.
  const bool cooled = cfg.get_choice("heat.tested", "hot", {"hot", "cooled"}) == "cooled";
  cfg.check_unknown();
  write_run_info(ctx.comm, ctx.out, cfg, "hot_compression", ctx.seed, ctx.command_line);
  Lab lab(ctx, setup);
  CsvWriter curves((ctx.out / "curves.csv").string(), curve_columns(), ctx.comm.root());
  CsvWriter cracks((ctx.out / "cracks.csv").string(), crack_columns(), ctx.comm.root());
  std::vector<LabOutcome> res;
  std::vector<HeatingOutcome> heat;
  const int per_t = static_cast<int>(setup.confinements.size());
  for (std::size_t k = 0; k < temps.size(); ++k) {
    const double target = temps[k] + kZeroC;
    HeatingOutcome h;
    h.target = target;
    Lab::Conditioning cond;
    if (std::abs(target - hs.start) > 1e-9)
      cond = [&](Engine& e, const Container& box) {
        h = heat_specimen(e, box, target, hs, nullptr);
        if (!cooled) return;
        // Back to the start temperature by the same furnace protocol; the broken bonds and
        // the time are those of both stages, the largest contact force that of the hot state.
        const HeatingOutcome c = heat_specimen(e, box, hs.start, hs, nullptr);
        h.time += c.time;
        h.strain_increments += c.strain_increments;
        h.broken_tension += c.broken_tension;
        h.broken_shear += c.broken_shear;
        h.wall_stress = c.wall_stress;  // what the test starts from
      };
    log::info("=== {:.0f} C ===", temps[k]);
    res.push_back(lab.run(setup.micro, curves, cracks, static_cast<int>(k) * per_t, cond));
    heat.push_back(h);
  }
  const std::string table = timing_report(lab.engine(), lab.engine().step_index());
  if (ctx.comm.root()) {
    std::string md = fmt::format("# UCS and triaxial tests on heated specimens ({})\n\n",
                                 cooled ? fmt::format("tested after cooling back to {:.0f} C", hs.start - kZeroC)
                                        : "tested hot") +
                     resolution(setup, res.front().particles) + "\n\n";
    std::string conf;
    for (double c : setup.confinements) conf += fmt::format("{}{:.3g}", conf.empty() ? "" : ", ", c / 1e6);
    md += fmt::format("Confinements {} MPa; walls {} while heating; thermal law '{}'. Lab and PFC3D values: Pan et al. "
                      "(2024), Appl. Sci. 14, 2258, Tables 3 and 4.\n\n",
                      conf, hs.servo_walls ? fmt::format("servo-controlled at {:.3g} Pa", hs.servo_stress) : "fixed",
                      lab.engine().settings().thermal_law.name);
    md += tables34_markdown(temps, res);
    md += std::string("\nHeating before the tests (broken bonds are those of the heating") +
          (cooled ? " and cooling" : "") + " alone):\n\n| T (C) | " + (cooled ? "heating + cooling" : "heating") +
          " time (h) | strain increments | bonds broken tension + shear | max contact force" + (cooled ? " hot" : "") +
          " (N) | largest wall stress after (MPa) | bonds broken unloading before the UCS test | strain recovered "
          "unloading, axial / lateral |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < heat.size(); ++k) {
      const HeatingOutcome& h = heat[k];
      const LoadingResult* u = res[k].ucs();
      const bool unloaded = u && u->unload_steps > 0;
      md += fmt::format("| {:.0f} | {:.3f} | {} | {} + {} | {:.4g} | {} | {} | {} |\n", h.target - kZeroC,
                        h.time / 3600.0, h.strain_increments, h.broken_tension, h.broken_shear, h.max_contact_force,
                        h.thermal_steps > 0 ? fmt::format("{:.4g}", h.wall_stress / 1e6) : "-",
                        unloaded ? fmt::format("{}", u->broken_before_loading) : "-",
                        unloaded ? fmt::format("{:.4g} / {:.4g}", u->unload_strain_axial, u->unload_strain_lateral)
                                 : "-");
    }
    md += "\n";
    md += kTimeMapping;
    write_text_atomic(ctx.out / "tables34.md", md);
    write_text_atomic(ctx.out / "tables34.csv", tables34_csv(temps, res, cooled));
    log::info("\n{}", md);
    std::string js = fmt::format("{{\n  \"tested\": \"{}\",\n  \"temperatures_C\": [", cooled ? "cooled" : "hot");
    for (std::size_t k = 0; k < temps.size(); ++k) js += fmt::format("{}{:.6g}", k ? ", " : "", temps[k]);
    js += "],\n  \"results\": [\n";
    for (std::size_t k = 0; k < res.size(); ++k)
      js += lab_summary_json(res[k], lab.elapsed(), ctx.comm.size) + (k + 1 < res.size() ? ",\n" : "\n");
    js += "  ]\n}\n";
    write_text_atomic(ctx.out / "summary.json", js);
    log::info("{}", table);
    write_text_atomic(ctx.out / "timing.txt", table);
    plot_compression(ctx.out);
    // Debian's interpreter, where python3-matplotlib installs; results do not depend on the plot.
    const std::string cmd = fmt::format("/usr/bin/python3 \"{}/tools/plot_tables34.py\" \"{}\" > /dev/null 2>&1",
                                        ROCKDEM_SOURCE_DIR, ctx.out.string());
    if (std::system(cmd.c_str()) == 0) log::info("plot: {}", (ctx.out / "tables34.png").string());
  }
  log::info("results in {}", ctx.out.string());
  return 0;
}

}  // namespace rockdem
