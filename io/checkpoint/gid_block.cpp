// The writer's first step: redistribute the owned particles so that rank r holds the r-th
// contiguous range of global ids, with their history and bonds, and sort them by gid. Then
// every particle-indexed dataset is a global array in gid order written as one hyperslab per
// rank, whatever the decomposition was, and a file reads back on any rank count.
// Splitters come from regular sampling (no assumption that gids are dense); the data moves
// column by column (one alltoallv per field), so that nothing is packed per particle.
#include <algorithm>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "io/checkpoint/internal.hpp"

namespace rockdem::ckpt {

namespace {

// Typed MPI_Alltoallv of plain-data elements (doubles, ids, Vec3 and the history structs
// built of them; Eigen's fixed-size vectors are arrays of doubles, copyable as bytes): `send`
// holds the elements for rank 0, then rank 1, ... (`count[r]` of them each); returns what
// every rank sent here, in rank order.
template <class T>
std::vector<T> exchange(const Comm& c, const std::vector<T>& send, const std::vector<std::size_t>& count) {
  static_assert(std::is_trivially_destructible_v<T> && std::is_standard_layout_v<T>);
  std::vector<int> sc(c.size), rc(c.size), sd(c.size), rd(c.size);
  for (int r = 0; r < c.size; ++r) {
    const std::size_t bytes = count[r] * sizeof(T);
    if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error("checkpoint: more than 2 GiB of one field for one rank");
    sc[r] = static_cast<int>(bytes);
  }
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, c.comm);
  std::exclusive_scan(sc.begin(), sc.end(), sd.begin(), 0);
  std::exclusive_scan(rc.begin(), rc.end(), rd.begin(), 0);
  std::vector<T> recv(static_cast<std::size_t>(rd.back() + rc.back()) / sizeof(T));
  MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_BYTE, recv.data(), rc.data(), rd.data(), MPI_BYTE, c.comm);
  return recv;
}

// Collective: rank r gets the gids in [split[r-1], split[r]), from a regular sample of
// c.size gids per rank.
std::vector<GlobalId> gid_splitters(const Comm& c, const ParticleStore& p) {
  const std::size_t n = p.n_owned;
  std::vector<GlobalId> g(p.gid.begin(), p.gid.begin() + static_cast<std::ptrdiff_t>(n));
  std::sort(g.begin(), g.end());
  std::vector<GlobalId> samples;
  if (n > 0)
    for (int k = 0; k < c.size; ++k) samples.push_back(g[static_cast<std::size_t>(k) * n / c.size]);
  int ns = static_cast<int>(samples.size());
  std::vector<int> counts(c.size), displs(c.size);
  MPI_Allgather(&ns, 1, MPI_INT, counts.data(), 1, MPI_INT, c.comm);
  std::exclusive_scan(counts.begin(), counts.end(), displs.begin(), 0);
  std::vector<GlobalId> all(static_cast<std::size_t>(displs.back() + counts.back()));
  MPI_Allgatherv(samples.data(), ns, MPI_INT64_T, all.data(), counts.data(), displs.data(), MPI_INT64_T, c.comm);
  std::sort(all.begin(), all.end());
  std::vector<GlobalId> split;
  for (int k = 1; k < c.size && !all.empty(); ++k)
    split.push_back(all[static_cast<std::size_t>(k) * all.size() / c.size]);
  return split;
}

// Where the particles go: `perm` lists them grouped by destination rank (a stable counting
// sort), with the counts per rank of particles, history entries and bonds.
struct Routing {
  std::vector<std::uint32_t> perm;
  std::vector<std::size_t> np, ne, nb;
};

Routing route(const Comm& c, const ParticleStore& p, const ContactHistory& h, const std::vector<GlobalId>& split) {
  const std::size_t n = p.n_owned;
  Routing rt;
  rt.np.assign(c.size, 0);
  rt.ne.assign(c.size, 0);
  rt.nb.assign(c.size, 0);
  std::vector<int> dest(n);
  for (std::size_t i = 0; i < n; ++i) {
    dest[i] = static_cast<int>(std::upper_bound(split.begin(), split.end(), p.gid[i]) - split.begin());
    ++rt.np[dest[i]];
    rt.ne[dest[i]] += h.count(i);
    const auto [b0, b1] = bond_range(h, i);
    rt.nb[dest[i]] += b1 - b0;
  }
  std::vector<std::size_t> start(c.size, 0);
  std::exclusive_scan(rt.np.begin(), rt.np.end(), start.begin(), std::size_t{0});
  rt.perm.resize(n);
  for (std::size_t i = 0; i < n; ++i) rt.perm[start[dest[i]]++] = static_cast<std::uint32_t>(i);
  return rt;
}

// Collective: every persistent field of the routed particles into `q`.
void send_particles(const Comm& c, const ParticleStore& p, const Routing& rt, ParticleStore& q) {
  const std::size_t n = p.n_owned;
  std::size_t nr = 0;
  for (const FieldInfo& fi : field_table()) {
    if (!fi.persist) continue;
    std::visit(
        [&](auto mem) {
          const auto& arr = p.*mem;
          using T = typename std::decay_t<decltype(arr)>::value_type;
          std::vector<T> sbuf(n);
          for (std::size_t k = 0; k < n; ++k) sbuf[k] = arr[rt.perm[k]];
          q.*mem = exchange(c, sbuf, rt.np);
          nr = (q.*mem).size();
        },
        fi.member);
  }
  q.resize(nr);  // the fields that do not persist
  q.n_owned = nr;
}

// Collective: the history entries and bonds of the routed particles into `qh`, whose CSR
// offsets follow the received particles (`nr` of them).
void send_history(const Comm& c, const ContactHistory& h, const Routing& rt, std::size_t nr, ContactHistory& qh) {
  const std::size_t n = rt.perm.size();
  std::vector<std::uint32_t> cnt(n), bcnt(n);
  std::vector<PartnerHistory> ent;
  std::vector<BondEntry> bonds;
  ent.reserve(h.entries.size());
  bonds.reserve(h.bonds.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = rt.perm[k];
    cnt[k] = static_cast<std::uint32_t>(h.count(i));
    ent.insert(ent.end(), h.entries.begin() + h.offset[i], h.entries.begin() + h.offset[i + 1]);
    const auto [b0, b1] = bond_range(h, i);
    bcnt[k] = b1 - b0;
    bonds.insert(bonds.end(), h.bonds.begin() + b0, h.bonds.begin() + b1);
  }
  const auto rcnt = exchange(c, cnt, rt.np);
  const auto rbcnt = exchange(c, bcnt, rt.np);
  qh.entries = exchange(c, ent, rt.ne);
  qh.bonds = exchange(c, bonds, rt.nb);
  qh.offset.assign(1, 0);
  qh.bond_offset.assign(1, 0);
  for (std::size_t k = 0; k < nr; ++k) {
    qh.offset.push_back(qh.offset.back() + rcnt[k]);
    qh.bond_offset.push_back(qh.bond_offset.back() + rbcnt[k]);
  }
  if (qh.offset.back() != qh.entries.size() || qh.bond_offset.back() != qh.bonds.size())
    throw std::logic_error("checkpoint: history counts do not match the entries received");
}

// Collective: global ids must be unique, so strictly increasing in `b.order` and across
// the rank boundaries.
void check_unique_gids(const Comm& c, const GidBlock& b) {
  const auto& gid = b.p->gid;
  bool ok = true;
  for (std::size_t k = 1; k < b.order.size(); ++k) ok = ok && gid[b.order[k - 1]] < gid[b.order[k]];
  const std::int64_t mine[3] = {static_cast<std::int64_t>(b.n()), b.n() ? gid[b.order.front()] : 0,
                                b.n() ? gid[b.order.back()] : 0};
  std::vector<std::int64_t> ends(3 * static_cast<std::size_t>(c.size));
  MPI_Allgather(mine, 3, MPI_INT64_T, ends.data(), 3, MPI_INT64_T, c.comm);
  std::optional<std::int64_t> last;
  for (int r = 0; r < c.size; ++r) {
    if (ends[3 * r] == 0) continue;
    if (last && ends[3 * r + 1] <= *last) ok = false;
    last = ends[3 * r + 2];
  }
  run_agreed(c, [&] {
    if (!ok) throw std::runtime_error("checkpoint: global particle ids are not unique");
  });
}

}  // namespace

GidBlock by_gid(const Comm& c, const ParticleStore& p, const ContactHistory& h) {
  GidBlock b;
  if (c.size == 1) {
    b.p = &p;
    b.h = &h;
  } else {
    const Routing rt = route(c, p, h, gid_splitters(c, p));
    send_particles(c, p, rt, b.own_p);
    send_history(c, h, rt, b.own_p.n_owned, b.own_h);
    b.p = &b.own_p;
    b.h = &b.own_h;
  }
  b.order.resize(b.p->n_owned);
  std::iota(b.order.begin(), b.order.end(), 0u);
  const auto& gid = b.p->gid;
  std::sort(b.order.begin(), b.order.end(), [&](auto x, auto y) { return gid[x] < gid[y]; });
  check_unique_gids(c, b);
  return b;
}

}  // namespace rockdem::ckpt
