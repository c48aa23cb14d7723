#include "parallel/migrate.hpp"

#include <algorithm>
#include <bit>
#include <numeric>

#include "core/bond_state_fields.hpp"

namespace rockdem {

namespace {
bool persist_field(const FieldInfo& f) { return f.persist; }

// A bond on the wire: its partner gid (bit-cast), then the BondState members.
constexpr std::size_t kBondWidth = 1 + kBondStateDoubles;

void pack_bond(const BondEntry& e, std::vector<double>& out) {
  out.push_back(std::bit_cast<double>(e.partner));
  append_bond_state(e.state, out);
}

const double* unpack_bond(const double* in, BondEntry& e) {
  e.partner = std::bit_cast<GlobalId>(in[0]);
  read_bond_state(in + 1, e.state);
  return in + kBondWidth;
}

void pack_history(const ContactHistory& h, std::size_t i, std::vector<double>& out) {
  out.push_back(static_cast<double>(h.count(i)));
  for (std::uint32_t k = h.offset[i]; k < h.offset[i + 1]; ++k) {
    const PartnerHistory& e = h.entries[k];
    out.push_back(std::bit_cast<double>(e.partner));
    out.push_back(e.state.fs.x());
    out.push_back(e.state.fs.y());
    out.push_back(e.state.fs.z());
    out.push_back(e.state.fn);
  }
  const std::size_t nb = h.bond_offset.size() == h.offset.size() ? h.bond_count(i) : 0;
  out.push_back(static_cast<double>(nb));
  for (std::size_t k = 0; k < nb; ++k) pack_bond(h.bonds[h.bond_offset[i] + k], out);
}

// Rebuild the CSR offsets after entries were appended per particle in order.
struct HistoryBuilder {
  ContactHistory out;
  void begin() {
    out.offset.assign(1, 0);
    out.entries.clear();
    out.bond_offset.assign(1, 0);
    out.bonds.clear();
  }
  void copy_from(const ContactHistory& h, std::size_t i) {
    out.entries.insert(out.entries.end(), h.entries.begin() + h.offset[i], h.entries.begin() + h.offset[i + 1]);
    out.offset.push_back(static_cast<std::uint32_t>(out.entries.size()));
    if (h.bond_offset.size() == h.offset.size())
      out.bonds.insert(out.bonds.end(), h.bonds.begin() + h.bond_offset[i], h.bonds.begin() + h.bond_offset[i + 1]);
    out.bond_offset.push_back(static_cast<std::uint32_t>(out.bonds.size()));
  }
  const double* unpack(const double* in) {
    const auto n = static_cast<std::size_t>(*in++);
    for (std::size_t k = 0; k < n; ++k, in += 5) {
      PartnerHistory e;
      e.partner = std::bit_cast<GlobalId>(in[0]);
      e.state.fs = Vec3(in[1], in[2], in[3]);
      e.state.fn = in[4];
      out.entries.push_back(e);
    }
    out.offset.push_back(static_cast<std::uint32_t>(out.entries.size()));
    const auto nb = static_cast<std::size_t>(*in++);
    for (std::size_t k = 0; k < nb; ++k) {
      BondEntry e;
      in = unpack_bond(in, e);
      out.bonds.push_back(e);
    }
    out.bond_offset.push_back(static_cast<std::uint32_t>(out.bonds.size()));
    return in;
  }
};
}  // namespace

long migrate(ParticleStore& p, ContactHistory& hist, const Decomposition& d, const Comm& c) {
  const std::size_t n = p.n_owned;
  if (hist.offset.size() != n + 1) hist.clear(n);
  std::vector<std::vector<double>> send(c.size);
  std::vector<char> leaving(n, 0);
  long sent = 0;
  if (c.size > 1) {
    for (std::size_t i = 0; i < n; ++i) {
      const int dest = d.owner_of(p.x[i]);
      if (dest == c.rank) continue;
      leaving[i] = 1;
      ++sent;
      pack_particle(p, i, persist_field, send[dest]);
      pack_history(hist, i, send[dest]);
    }
  }
  HistoryBuilder hb;
  if (sent == 0) {
    hb.out = std::move(hist);  // nobody leaves: keep it as is (no copy at the memory peak)
  } else {
    hb.begin();
    for (std::size_t i = 0; i < n; ++i)
      if (!leaving[i]) hb.copy_from(hist, i);
    hist = ContactHistory{};  // free it before the arrivals are unpacked
    p.erase_owned(leaving);
  }
  if (c.size > 1) {
    const std::vector<double> recv = alltoallv(c, send);
    const std::size_t width = packed_size(persist_field);
    const double* in = recv.data();
    const double* end = recv.data() + recv.size();
    while (in < end) {
      const std::size_t i = p.push_back_default();
      p.n_owned = i + 1;
      in += unpack_particle(p, i, persist_field, in);
      in = hb.unpack(in);
      p.x_build[i] = p.x[i];
    }
    (void)width;
  }
  hist = std::move(hb.out);
  return sent;
}

void sort_owned_by_cell(ParticleStore& p, ContactHistory& hist, const Decomposition& d) {
  const std::size_t n = p.n_owned;
  std::vector<int> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = d.cell_of(p.x[i]);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // (cell, gid) is a canonical order: it depends on positions and ids only, not on the
  // history of the run, so a restart reproduces the same summation order.
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return key[a] != key[b] ? key[a] < key[b] : p.gid[a] < p.gid[b]; });
  // One field at a time through a scratch array: the extra memory is one field, not a
  // second copy of the whole store (this sets the peak memory of a run).
  for (const FieldInfo& fi : field_table())
    std::visit(
        [&](auto mem) {
          auto& arr = p.*mem;
          std::remove_reference_t<decltype(arr)> tmp(n);
          for (std::size_t k = 0; k < n; ++k) tmp[k] = arr[order[k]];
          std::copy(tmp.begin(), tmp.end(), arr.begin());
        },
        fi.member);
  if (hist.offset.size() == n + 1) {
    HistoryBuilder hb;
    hb.begin();
    hb.out.offset.reserve(n + 1);
    hb.out.bond_offset.reserve(n + 1);
    hb.out.entries.reserve(hist.entries.size());
    hb.out.bonds.reserve(hist.bonds.size());
    for (std::size_t k = 0; k < n; ++k) hb.copy_from(hist, order[k]);
    hist = std::move(hb.out);
  }
}

}  // namespace rockdem
