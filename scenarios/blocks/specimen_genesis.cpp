#include "scenarios/blocks/specimen_genesis.hpp"

#include <fmt/format.h>

#include "io/log.hpp"

namespace rockdem {

GenesisModuli read_genesis_moduli(Config& cfg, const EngineSettings& engine) {
  GenesisModuli m;
  m.fric = cfg.get_double("pack.fric", 0.0, Range::non_negative());
  m.emod = cfg.get_double("pack.emod", engine.contact.emod, Range::positive());
  m.for_emod = cfg.get_double("pack.genesis_for_emod", engine.contact.emod, Range::positive());
  if (m.emod != m.for_emod && (m.fric != 0.0 || engine.motion.gravity.squaredNorm() != 0.0))
    throw ConfigError(
        fmt::format("{}: key 'pack.emod': a genesis modulus other than the material's needs a "
                    "frictionless genesis without gravity (pack.fric = 0, gravity 0)",
                    cfg.source()));
  return m;
}

SpecimenGenesis::SpecimenGenesis(RunContext& ctx, Engine& e, const Container& box, const GenesisSetup& g,
                                 double material_emod, StageLog* stages)
    : ctx_(ctx), e_(e), box_(box), g_(g), log_(stages) {
  e_.set_domain(box_.bounding_box(2.0 * g_.spec.radius_max));
  snaps_ = std::make_unique<SnapshotSeries>((ctx_.out / "snapshots").string(), "particles");
  if (log_ && log_->restarting()) {
    // The first genesis is finished (later ones come back through remake) or in progress.
    snaps_->resume(ctx_.comm, log_->restart_step());
    genesis_settings_ = e_.settings();
    rec_ = std::make_unique<PackRecorder>(ctx_, e_, box_, log_->restart_step());
    if (!replay_finished(1)) run(material_emod);
    return;
  }
  scale0_ = box_.generate(e_, g_.spec, g_.pack.porosity, ctx_.seed);
  e_.initialize();
  genesis_settings_ = e_.settings();
  if (log_)
    log_->save_specimen("lattice", e_);
  else
    lattice_ = SpecimenState::save(e_);
  rec_ = std::make_unique<PackRecorder>(ctx_, e_, box_);
  run(material_emod);
}

std::string SpecimenGenesis::stage() const { return fmt::format("genesis{}", count_); }

void SpecimenGenesis::remake(double material_emod) {
  if (!replay_finished(count_ + 1)) run(material_emod);
}

bool SpecimenGenesis::replay_finished(int n) {
  const Json* done = log_ ? log_->finished(fmt::format("genesis{}", n)) : nullptr;
  if (!done) return false;
  count_ = n;
  packed_for_emod_ = done->at("material_emod").get<double>();
  scale0_ = done->at("scale0").get<double>();
  return true;
}

void SpecimenGenesis::run(double material_emod) {
  // Every genesis starts from the settings of the first one (bonding may have widened the
  // skin and changed the stiffness ratio), so it is the genesis a fresh run makes for this
  // modulus; the settings go back first, so the lattice is restored with the genesis skin.
  // (The bond law that bonding set matters only to bonds, and the lattice has none.)
  LinearContactParams law = genesis_settings_.contact;
  law.emod = g_.pack_emod;
  e_.set_contact_law(law);
  e_.set_skin(genesis_settings_.skin);
  ++count_;
  PackSettings ps = g_.pack;
  ps.stress = g_.pack.stress * g_.pack_emod / material_emod;
  PackPosition from;
  if (log_ && log_->resuming(stage())) {
    const ScenarioState st = log_->restore(e_).meta.state;
    from = PackPosition::from_state(st);
    scale0_ = st.get("pack.scale0");
    log::info("genesis: resuming stage {} (growth step {}, {} steps into it)", from.stage, from.growth,
              from.steps_done);
  } else {
    if (count_ > 1) lattice().load(e_);
    log::info("genesis: E_g = {:.4g} GPa, servo stress {:.4g} kPa = the geometry of E* = {:.4g} GPa at {:.4g} kPa",
              g_.pack_emod / 1e9, ps.stress / 1e3, material_emod / 1e9, g_.pack.stress / 1e3);
  }
  if (log_) log_->begin_external(stage());
  const PackResult pr = run_pack_stages(e_, box_, g_.spec, ps, scale0_, ctx_.seed, *rec_, *snaps_,
                                        log_ ? &log_->checkpointer() : nullptr, from);
  if (pr.stopped) log_->stopped(e_);
  if (!pr.converged) log::warn("genesis: the packing did not reach the unbalanced-ratio tolerance");
  // Quasi-static density scaling (physics.md §11.3): heavier inertia, larger stable dt; the
  // heat masses stay, so heat still flows in physical time.
  if (g_.mass_scale > 1.0) scale_inertial_mass(e_.particles(), g_.mass_scale);
  if (g_.heat_capacity.bulk) {
    const ContainerState cs = box_.measure(e_, e_.stats().ball_volume);
    const double f = g_.heat_capacity.factor(g_.spec.density, cs.porosity);
    scale_heat_mass(e_.particles(), f);
    log::info(
        "heat capacity 'bulk': heat masses x {:.4g} = {:.4g} / ({:.4g} x (1 - {:.4f})), the rock at {:.4g} kg/m^3", f,
        g_.heat_capacity.bulk_density, g_.spec.density, cs.porosity, g_.heat_capacity.bulk_density);
  }
  packed_for_emod_ = material_emod;
  if (log_) {
    log_->save_specimen("packed", e_);
    log_->finish(stage(), Json{{"material_emod", packed_for_emod_}, {"scale0", scale0_}});
  } else {
    packed_ = SpecimenState::save(e_);
  }
}

}  // namespace rockdem
