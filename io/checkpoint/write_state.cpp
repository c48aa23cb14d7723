// What goes into a checkpoint file: one function per group of the layout documented in
// io/checkpoint/checkpoint.hpp, called in the file's order. Particle-indexed data comes from the
// gid-ordered block (io/checkpoint/gid_block.cpp), so each rank writes one hyperslab; data
// replicated on every rank (walls, clock, counters) is written by rank 0.
#include <csignal>
#include <ctime>
#include <type_traits>

#include <fmt/format.h>

#include "core/bond_state_fields.hpp"
#include "io/checkpoint/internal.hpp"
#include "io/checkpoint/writer.hpp"
#include "rockdem_version.hpp"

namespace rockdem::ckpt {

namespace {

std::string utc_now() {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

// Every persistent field, in gid order.
void write_particles(Writer& w, const GidBlock& blk, const Block& pb) {
  const ParticleStore& p = *blk.p;
  const auto& ord = blk.order;
  const std::size_t n = blk.n();
  w.group("/particles");
  for (const FieldInfo& fi : field_table()) {
    if (!fi.persist) continue;
    std::visit(
        [&](auto mem) {
          const auto& arr = p.*mem;
          using T = typename std::decay_t<decltype(arr)>::value_type;
          const std::string name = fmt::format("/particles/{}", fi.name);
          if constexpr (std::is_same_v<T, Vec3>) {
            std::vector<double> buf(3 * n);
            for (std::size_t k = 0; k < n; ++k)
              for (int d = 0; d < 3; ++d) buf[3 * k + d] = arr[ord[k]][d];
            w.rows(name, 3, buf.data(), pb);
          } else {
            std::vector<T> buf(n);
            for (std::size_t k = 0; k < n; ++k) buf[k] = arr[ord[k]];
            w.rows(name, 1, buf.data(), pb);
          }
        },
        fi.member);
  }
}

// Contact history, per particle in the same order.
void write_contacts(const Comm& c, Writer& w, const GidBlock& blk, const Block& pb) {
  const ContactHistory& h = *blk.h;
  const std::size_t n = blk.n();
  std::vector<std::uint32_t> count(n);
  std::vector<GlobalId> partner;
  std::vector<double> fs, fn;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = blk.order[k];
    count[k] = static_cast<std::uint32_t>(h.count(i));
    for (std::uint32_t q = h.offset[i]; q < h.offset[i + 1]; ++q) {
      const PartnerHistory& en = h.entries[q];
      partner.push_back(en.partner);
      fs.insert(fs.end(), {en.state.fs.x(), en.state.fs.y(), en.state.fs.z()});
      fn.push_back(en.state.fn);
    }
  }
  const Block eb = block_of(c, partner.size());
  w.group("/contacts");
  w.rows("/contacts/count", 1, count.data(), pb);
  w.rows("/contacts/partner", 1, partner.data(), eb);
  w.rows("/contacts/shear_force", 3, fs.data(), eb);
  w.rows("/contacts/normal_force", 1, fn.data(), eb);
}

// Bonds (intact ones; a broken bond is an ordinary contact), owned by the lower gid: one
// column per BondState member (core/bond_state_fields.hpp). Returns this rank's bond count.
long write_bonds(const Comm& c, Writer& w, const GidBlock& blk, const Block& pb) {
  const ContactHistory& h = *blk.h;
  const std::size_t n = blk.n();
  std::vector<std::uint32_t> count(n);
  std::vector<GlobalId> partner;
  std::vector<BondState> st;
  for (std::size_t k = 0; k < n; ++k) {
    const auto [b0, b1] = bond_range(h, blk.order[k]);
    count[k] = b1 - b0;
    for (std::uint32_t q = b0; q < b1; ++q) {
      partner.push_back(h.bonds[q].partner);
      st.push_back(h.bonds[q].state);
    }
  }
  const Block bb = block_of(c, partner.size());
  w.group("/bonds");
  w.rows("/bonds/count", 1, count.data(), pb);
  w.rows("/bonds/partner", 1, partner.data(), bb);
  for (const BondVec3Field& f : kBondVec3Fields) {
    std::vector<double> buf;
    buf.reserve(3 * st.size());
    for (const BondState& s : st) buf.insert(buf.end(), {(s.*f.member).x(), (s.*f.member).y(), (s.*f.member).z()});
    w.rows(fmt::format("/bonds/{}", f.name), 3, buf.data(), bb);
  }
  for (const BondRealField& f : kBondRealFields) {
    std::vector<double> buf;
    buf.reserve(st.size());
    for (const BondState& s : st) buf.push_back(s.*f.member);
    w.rows(fmt::format("/bonds/{}", f.name), 1, buf.data(), bb);
  }
  std::vector<std::uint8_t> status;
  for (const BondState& s : st) status.push_back(static_cast<std::uint8_t>(s.status));
  w.rows(fmt::format("/bonds/{}", kBondStatusField), 1, status.data(), bb);
  return static_cast<long>(partner.size());
}

// The clock, counters, RNG seed and cell grid.
void write_engine(Engine& e, const CheckpointMeta& meta, Writer& w) {
  const Comm& c = e.comm();
  const EngineCounters& k = e.counters();
  const std::int64_t counters[4] = {k.rebuilds, k.dangerous, k.repartitions, c.sum(k.migrated)};
  const Box& box = e.settings().domain;
  const double domain[6] = {box.lo.x(), box.lo.y(), box.lo.z(), box.hi.x(), box.hi.y(), box.hi.z()};
  w.group("/engine");
  w.scalar("/engine/time", e.time());
  w.scalar("/engine/dt", e.dt());
  w.scalar("/engine/step", static_cast<std::int64_t>(e.step_index()));
  w.scalar("/engine/seed", static_cast<std::uint64_t>(meta.seed));
  w.small("/engine/counters", 1, 4, counters);
  w.small("/engine/domain", 3, 2, domain);
  const EngineState& st = e.state();
  const std::int64_t broken[2] = {c.sum(st.broken_tension), c.sum(st.broken_shear)};
  w.small("/engine/broken_bonds", 1, 2, broken);
  const Decomposition& d = e.decomposition();
  std::vector<std::int32_t> owners(d.owner_map().begin(), d.owner_map().end());
  const auto dims = d.dims();
  const std::int32_t dims32[3] = {dims[0], dims[1], dims[2]};
  w.group("/decomposition");
  w.small("/decomposition/owner_map", 1, owners.size(), owners.data());
  w.small("/decomposition/dims", 1, 3, dims32);
  w.scalar("/decomposition/ranks", static_cast<std::int32_t>(c.size));
}

// The root attributes: what `rockdem info` and h5dump show first, and the format check.
void write_root_attributes(const Engine& e, const CheckpointMeta& meta, Writer& w, const Block& pb, std::size_t entries,
                           long bonds) {
  const Comm& c = e.comm();
  w.attr("format", std::string(kFormat));
  w.attr("layout_version", static_cast<std::int32_t>(kCheckpointLayoutVersion));
  w.attr("rockdem_version", std::string(kVersion));
  w.attr("git_revision", std::string(kGitRevision));
  w.attr("created", utc_now());
  w.attr("scenario", meta.scenario);
  w.attr("step", static_cast<std::int64_t>(e.step_index()));
  w.attr("time", e.time());
  w.attr("particles", static_cast<std::int64_t>(pb.total));
  w.attr("contacts", static_cast<std::int64_t>(c.sum(static_cast<long>(entries))));
  w.attr("walls", static_cast<std::int64_t>(e.walls().size()));
  w.attr("ranks", static_cast<std::int32_t>(c.size));
  w.attr("checksum", std::string(kChecksumNote));
  w.attr("bonds", static_cast<std::int64_t>(c.sum(bonds)));
}

}  // namespace

void write_state(Engine& e, const CheckpointMeta& meta, const GidBlock& blk, const std::string& path, bool kill) {
  const Comm& c = e.comm();
  Writer w(c, path);
  const Block pb = block_of(c, blk.n());
  write_particles(w, blk, pb);
  if (kill) {
    // Test hook (ROCKDEM_TEST_KILL_DURING_CHECKPOINT): die with half a file on disk.
    w.flush();
    c.barrier();
    std::raise(SIGKILL);
  }
  write_contacts(c, w, blk, pb);
  const long bonds = write_bonds(c, w, blk, pb);
  write_walls(w, e.walls());
  write_engine(e, meta, w);
  write_scenario(w, meta);
  write_root_attributes(e, meta, w, pb, blk.h->entries.size(), bonds);
  w.close();
}

}  // namespace rockdem::ckpt
