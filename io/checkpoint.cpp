#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <numeric>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/checksum.hpp"
#include "io/h5_util.hpp"
#include "rockdem_version.hpp"

namespace rockdem {

double ScenarioState::get(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) throw CheckpointError(fmt::format("the checkpoint has no scenario value '{}'", key));
  return it->second;
}

namespace {

namespace fs = std::filesystem;
using h5::Handle;

static_assert(std::endian::native == std::endian::little,
              "checksums are computed over the in-memory bytes, which must match the little-endian file types");
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as N x 3 doubles");
// The history and bond columns below list every member; these fail when a member is added,
// so the columns (and kCheckpointLayoutVersion) are updated with it.
static_assert(sizeof(ContactState) == sizeof(Vec3) + sizeof(double), "ContactState changed: update /contacts");
static_assert(sizeof(BondState) == 3 * sizeof(Vec3) + 6 * sizeof(double) + 8, "BondState changed: update /bonds");

constexpr const char* kFormat = "rockdem checkpoint";
constexpr const char* kChecksumNote =
    "attribute crc32 on every dataset: CRC-32 (zlib polynomial) of the dataset's bytes as stored "
    "(little-endian), rows in order";

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ---------------------------------------------------------------------------------------
// Cross-rank agreement: an error on one rank must stop all of them in step.

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& ex) {
    return ex.what();
  }
  return {};
}

// Collective: if any rank's `err` is non-empty, every rank throws the message of the lowest
// such rank (CheckpointError when reading a checkpoint, std::runtime_error when writing).
void agree(const Comm& c, const std::string& err, bool reading) {
  int mine = err.empty() ? c.size : c.rank, first = c.size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, c.comm);
  if (first == c.size) return;
  std::string msg = err;
  int len = c.rank == first ? static_cast<int>(msg.size()) : 0;
  MPI_Bcast(&len, 1, MPI_INT, first, c.comm);
  msg.resize(static_cast<std::size_t>(len));
  MPI_Bcast(msg.data(), len, MPI_CHAR, first, c.comm);
  if (reading) throw CheckpointError(msg);
  throw std::runtime_error(msg);
}

// ---------------------------------------------------------------------------------------
// Particles of this rank's contiguous block of global ids, in gid order.

struct GidBlock {
  const ParticleStore* p = nullptr;
  const ContactHistory* h = nullptr;
  std::vector<std::uint32_t> order;  // indices into *p, by increasing gid
  ParticleStore own_p;               // the received particles (more than one rank)
  ContactHistory own_h;
  std::size_t n() const { return order.size(); }
};

std::pair<std::uint32_t, std::uint32_t> bond_range(const ContactHistory& h, std::size_t i) {
  if (h.bond_offset.size() != h.offset.size()) return {0, 0};
  return {h.bond_offset[i], h.bond_offset[i + 1]};
}

// Typed MPI_Alltoallv of plain-data elements (doubles, ids, Vec3 and the history structs
// built of them; Eigen's fixed-size vectors are arrays of doubles, copyable as bytes): `send` holds the elements for rank 0,
// then rank 1, ... (`count[r]` of them each); returns what every rank sent here, in rank order.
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

// Redistribute the owned particles so that rank r holds the r-th contiguous range of
// global ids (splitters by regular sampling: no assumption that gids are dense), with
// their history and bonds. Column by column (one alltoallv per field), so that nothing is
// packed per particle. Collective.
GidBlock by_gid(const Comm& c, const ParticleStore& p, const ContactHistory& h) {
  GidBlock b;
  const std::size_t n = p.n_owned;
  if (c.size == 1) {
    b.p = &p;
    b.h = &h;
  } else {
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
    std::vector<GlobalId> split;  // rank r gets gids in [split[r-1], split[r])
    for (int k = 1; k < c.size && !all.empty(); ++k) split.push_back(all[static_cast<std::size_t>(k) * all.size() / c.size]);
    // Particles grouped by destination (a stable counting sort), and the counts per rank of
    // particles, history entries and bonds.
    std::vector<int> dest(n);
    std::vector<std::size_t> np(c.size, 0), ne(c.size, 0), nb(c.size, 0);
    for (std::size_t i = 0; i < n; ++i) {
      dest[i] = static_cast<int>(std::upper_bound(split.begin(), split.end(), p.gid[i]) - split.begin());
      ++np[dest[i]];
      ne[dest[i]] += h.count(i);
      const auto [b0, b1] = bond_range(h, i);
      nb[dest[i]] += b1 - b0;
    }
    std::vector<std::size_t> start(c.size, 0);
    std::exclusive_scan(np.begin(), np.end(), start.begin(), std::size_t{0});
    std::vector<std::uint32_t> perm(n);
    for (std::size_t i = 0; i < n; ++i) perm[start[dest[i]]++] = static_cast<std::uint32_t>(i);
    dest.clear();
    dest.shrink_to_fit();

    ParticleStore& q = b.own_p;
    std::size_t nr = 0;
    for (const FieldInfo& fi : field_table()) {
      if (!fi.persist) continue;
      std::visit(
          [&](auto mem) {
            const auto& arr = p.*mem;
            using T = typename std::decay_t<decltype(arr)>::value_type;
            std::vector<T> sbuf(n);
            for (std::size_t k = 0; k < n; ++k) sbuf[k] = arr[perm[k]];
            q.*mem = exchange(c, sbuf, np);
            nr = (q.*mem).size();
          },
          fi.member);
    }
    q.resize(nr);  // the fields that do not persist
    q.n_owned = nr;

    ContactHistory& qh = b.own_h;
    std::vector<std::uint32_t> cnt(n), bcnt(n);
    std::vector<PartnerHistory> ent;
    std::vector<BondEntry> bonds;
    ent.reserve(h.entries.size());
    bonds.reserve(h.bonds.size());
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = perm[k];
      cnt[k] = static_cast<std::uint32_t>(h.count(i));
      ent.insert(ent.end(), h.entries.begin() + h.offset[i], h.entries.begin() + h.offset[i + 1]);
      const auto [b0, b1] = bond_range(h, i);
      bcnt[k] = b1 - b0;
      bonds.insert(bonds.end(), h.bonds.begin() + b0, h.bonds.begin() + b1);
    }
    const auto rcnt = exchange(c, cnt, np);
    const auto rbcnt = exchange(c, bcnt, np);
    qh.entries = exchange(c, ent, ne);
    qh.bonds = exchange(c, bonds, nb);
    qh.offset.assign(1, 0);
    qh.bond_offset.assign(1, 0);
    for (std::size_t k = 0; k < nr; ++k) {
      qh.offset.push_back(qh.offset.back() + rcnt[k]);
      qh.bond_offset.push_back(qh.bond_offset.back() + rbcnt[k]);
    }
    if (qh.offset.back() != qh.entries.size() || qh.bond_offset.back() != qh.bonds.size())
      throw std::logic_error("checkpoint: history counts do not match the entries received");
    b.p = &q;
    b.h = &qh;
  }
  b.order.resize(b.p->n_owned);
  std::iota(b.order.begin(), b.order.end(), 0u);
  const auto& gid = b.p->gid;
  std::sort(b.order.begin(), b.order.end(), [&](auto x, auto y) { return gid[x] < gid[y]; });
  // Global ids must be unique: strictly increasing here and across the rank boundaries.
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
  agree(c, c.any(!ok) ? std::string("checkpoint: global particle ids are not unique") : std::string(), false);
  return b;
}

// ---------------------------------------------------------------------------------------
// Walls as rows of plain numbers. A new wall shape is a compile error here until it has
// its columns (and kCheckpointLayoutVersion is bumped).

template <class>
inline constexpr bool kAlwaysFalse = false;

struct WallRow {
  int shape = 0;  // 0 plane, 1 cylinder
  Vec3 point = Vec3::Zero(), direction = Vec3::Zero(), velocity = Vec3::Zero();
  double radius = 0.0, radial_velocity = 0.0;
};

WallRow wall_row(const Wall& w) {
  WallRow r;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, PlaneWall>) {
          r = {0, s.point, s.normal, s.velocity, 0.0, 0.0};
        } else if constexpr (std::is_same_v<T, CylinderWall>) {
          r = {1, s.axis_point, s.axis, Vec3::Zero(), s.radius, s.radial_velocity};
        } else {
          static_assert(kAlwaysFalse<T>, "a wall shape without checkpoint columns");
        }
      },
      w.shape);
  return r;
}

const char* shape_name(int shape) { return shape == 0 ? "plane" : shape == 1 ? "cylinder" : "unknown"; }

int shape_code(const Wall& w) { return wall_row(w).shape; }

void apply_wall_row(Wall& w, const WallRow& r) {
  std::visit(
      [&](auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, PlaneWall>) {
          s.point = r.point;
          s.normal = r.direction;
          s.velocity = r.velocity;
        } else if constexpr (std::is_same_v<T, CylinderWall>) {
          s.axis_point = r.point;
          s.axis = r.direction;
          s.radius = r.radius;
          s.radial_velocity = r.radial_velocity;
        } else {
          static_assert(kAlwaysFalse<T>, "a wall shape without checkpoint columns");
        }
      },
      w.shape);
}

// ---------------------------------------------------------------------------------------
// Writing.

struct Block {
  hsize_t offset = 0, count = 0, total = 0;
};

Block block_of(const Comm& c, std::size_t n) {
  const long ln = static_cast<long>(n);
  return {static_cast<hsize_t>(c.exscan(ln)), static_cast<hsize_t>(n), static_cast<hsize_t>(c.sum(ln))};
}

class Writer {
 public:
  Writer(const Comm& c, std::string path) : c_(c), path_(std::move(path)) {
    Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "creating file access properties"), H5Pclose);
    check(H5Pset_fapl_mpio(fapl, c_.comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
    // Superblock v3 and v2 object headers: HDF5 checksums all of its own metadata, so a
    // damaged header is refused by HDF5 and damaged data by our crc32 attributes.
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_LATEST), "H5Pset_libver_bounds");
    check(H5Pset_coll_metadata_write(fapl, true), "H5Pset_coll_metadata_write");
    file_ = Handle(check(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "creating the file"), H5Fclose);
    dxpl_ = Handle(check(H5Pcreate(H5P_DATASET_XFER), "creating transfer properties"), H5Pclose);
    check(H5Pset_dxpl_mpio(dxpl_, H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");
    dcpl_ = Handle(check(H5Pcreate(H5P_DATASET_CREATE), "creating dataset properties"), H5Pclose);
    // Every byte is written by us: skip HDF5's fill-value pass over the allocated space.
    check(H5Pset_fill_time(dcpl_, H5D_FILL_TIME_NEVER), "H5Pset_fill_time");
  }

  void group(const char* name) {
    Handle g(check(H5Gcreate2(file_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), fmt::format("creating {}", name)),
             H5Gclose);
  }

  // Collective: this rank's block of a global array (rows of `comps` elements).
  template <class T>
  void rows(const std::string& name, int comps, const T* data, const Block& b) {
    const auto [mem, disk] = h5::types<T>();
    const std::uint64_t bytes = b.count * static_cast<hsize_t>(comps) * sizeof(T);
    const std::uint32_t crc = crc32_across_ranks(c_, crc32_bytes(0, data, bytes), bytes);
    write(name, disk, mem, comps, b, data, crc, false);
  }

  // The same data on every rank (walls, clock, ...): rank 0 writes it.
  template <class T>
  void small(const std::string& name, int comps, std::size_t n, const T* data, bool scalar = false) {
    const auto [mem, disk] = h5::types<T>();
    const std::uint32_t crc = crc32_bytes(0, data, n * static_cast<std::size_t>(comps) * sizeof(T));
    write(name, disk, mem, comps, {0, c_.root() ? n : 0, n}, data, crc, scalar);
  }
  template <class T>
  void scalar(const std::string& name, const T& v) {
    small(name, 1, 1, &v, true);
  }

  void strings(const std::string& name, const std::vector<std::string>& v, bool scalar = false) {
    std::size_t len = 1;
    for (const auto& s : v) len = std::max(len, s.size() + 1);
    std::vector<char> buf(len * v.size(), '\0');
    for (std::size_t k = 0; k < v.size(); ++k) std::memcpy(&buf[k * len], v[k].data(), v[k].size());
    Handle type(check(H5Tcopy(H5T_C_S1), "H5Tcopy"), H5Tclose);
    check(H5Tset_size(type, len), "H5Tset_size");
    const std::uint32_t crc = crc32_bytes(0, buf.data(), buf.size());
    write(name, type, type, 1, {0, c_.root() ? v.size() : 0, v.size()}, buf.data(), crc, scalar);
  }
  void text(const std::string& name, const std::string& s) { strings(name, {s}, true); }

  template <class T>
  void attr(const char* name, const T& value) {
    const auto [mem, disk] = h5::types<T>();
    const std::string what = fmt::format("writing attribute {}", name);
    Handle space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
    Handle a(check(H5Acreate2(file_, name, disk, space, H5P_DEFAULT, H5P_DEFAULT), what), H5Aclose);
    check(H5Awrite(a, mem, &value), what);
  }
  void attr(const char* name, const std::string& value) {
    const std::string what = fmt::format("writing attribute {}", name);
    Handle type(check(H5Tcopy(H5T_C_S1), what), H5Tclose);
    check(H5Tset_size(type, value.size() + 1), what);
    Handle space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
    Handle a(check(H5Acreate2(file_, name, type, space, H5P_DEFAULT, H5P_DEFAULT), what), H5Aclose);
    check(H5Awrite(a, type, value.c_str()), what);
  }

  void flush() { check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the file"); }
  void close() {
    dxpl_.close();
    dcpl_.close();
    // Closing writes the remaining metadata, so its failure means a broken file.
    if (file_.close() < 0) fail("closing the file");
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  [[noreturn]] void fail(std::string_view what) const {
    const std::string cause = h5::innermost_error();
    throw std::runtime_error(
        fmt::format("checkpoint {}: {} failed{}{}", path_, what, cause.empty() ? "" : ": ", cause));
  }
  hid_t check(hid_t id, std::string_view what) const {
    if (id < 0) fail(what);
    return id;
  }

  void write(const std::string& name, hid_t disk, hid_t mem, int comps, const Block& b, const void* data,
             std::uint32_t crc, bool scalar) {
    const std::string what = fmt::format("writing dataset {}", name);
    const int ndims = comps == 1 ? 1 : 2;
    const std::array<hsize_t, 2> global{b.total, static_cast<hsize_t>(comps)};
    const std::array<hsize_t, 2> local{b.count, static_cast<hsize_t>(comps)};
    const std::array<hsize_t, 2> start{b.offset, 0};
    Handle fspace(check(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(ndims, global.data(), nullptr), what),
                  H5Sclose);
    Handle dset(check(H5Dcreate2(file_, name.c_str(), disk, fspace, H5P_DEFAULT, dcpl_, H5P_DEFAULT), what),
                H5Dclose);
    if (b.total > 0) {  // an empty array has no storage to write into
      Handle mspace(check(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(ndims, local.data(), nullptr), what),
                    H5Sclose);
      if (b.count == 0) {
        check(H5Sselect_none(fspace), what);
        check(H5Sselect_none(mspace), what);
      } else if (!scalar) {
        check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, local.data(), nullptr), what);
      }
      check(H5Dwrite(dset, mem, mspace, fspace, dxpl_, data), what);
    }
    Handle space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
    Handle a(check(H5Acreate2(dset, "crc32", H5T_STD_U32LE, space, H5P_DEFAULT, H5P_DEFAULT), what), H5Aclose);
    check(H5Awrite(a, H5T_NATIVE_UINT32, &crc), what);
    names_.push_back(name);
  }

  Comm c_;
  std::string path_;
  Handle file_, dxpl_, dcpl_;
  std::vector<std::string> names_;
};

std::string utc_now() {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

void write_file(Engine& e, const CheckpointMeta& meta, const GidBlock& blk, const std::string& path, bool kill) {
  const Comm& c = e.comm();
  Writer w(c, path);
  const ParticleStore& p = *blk.p;
  const ContactHistory& h = *blk.h;
  const auto& ord = blk.order;
  const std::size_t n = blk.n();

  // Particles: every persistent field, in gid order.
  const Block pb = block_of(c, n);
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
  if (kill) {
    // Test hook (ROCKDEM_TEST_KILL_DURING_CHECKPOINT): die with half a file on disk.
    w.flush();
    c.barrier();
    std::raise(SIGKILL);
  }

  // Contact history, per particle in the same order.
  {
    std::vector<std::uint32_t> count(n);
    std::vector<GlobalId> partner;
    std::vector<double> fs, fn;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = ord[k];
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

  // Bonds (intact ones; a broken bond is an ordinary contact), owned by the lower gid.
  {
    std::vector<std::uint32_t> count(n);
    std::vector<GlobalId> partner;
    std::vector<BondState> st;
    for (std::size_t k = 0; k < n; ++k) {
      const auto [b0, b1] = bond_range(h, ord[k]);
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
    auto vec = [&](const char* name, Vec3 BondState::*m) {
      std::vector<double> buf;
      buf.reserve(3 * st.size());
      for (const BondState& s : st) buf.insert(buf.end(), {(s.*m).x(), (s.*m).y(), (s.*m).z()});
      w.rows(fmt::format("/bonds/{}", name), 3, buf.data(), bb);
    };
    auto real = [&](const char* name, double BondState::*m) {
      std::vector<double> buf;
      buf.reserve(st.size());
      for (const BondState& s : st) buf.push_back(s.*m);
      w.rows(fmt::format("/bonds/{}", name), 1, buf.data(), bb);
    };
    vec("shear_force", &BondState::fs);
    vec("twist_moment", &BondState::mt);
    vec("bend_moment", &BondState::mb);
    real("normal_force", &BondState::fn);
    real("radius", &BondState::radius);
    real("kn", &BondState::kn);
    real("ks", &BondState::ks);
    real("tensile_strength", &BondState::ten);
    real("cohesion", &BondState::coh);
    std::vector<std::uint8_t> status;
    for (const BondState& s : st) status.push_back(static_cast<std::uint8_t>(s.status));
    w.rows("/bonds/status", 1, status.data(), bb);
  }

  // Walls, replicated on every rank: rank 0 writes them.
  {
    const auto& walls = e.walls();
    const std::size_t nw = walls.size();
    std::vector<std::string> name;
    std::vector<std::int32_t> shape;
    std::vector<double> point, dir, vel, radius, rvel, fric, force, normal, stiff, temp, heat, moved;
    std::vector<std::int64_t> contacts;
    auto push3 = [](std::vector<double>& v, const Vec3& x) { v.insert(v.end(), {x.x(), x.y(), x.z()}); };
    for (const Wall& wl : walls) {
      const WallRow r = wall_row(wl);
      name.push_back(wl.name);
      shape.push_back(r.shape);
      push3(point, r.point);
      push3(dir, r.direction);
      push3(vel, r.velocity);
      radius.push_back(r.radius);
      rvel.push_back(r.radial_velocity);
      fric.push_back(wl.fric);
      push3(force, wl.force);
      normal.push_back(wl.normal_force);
      contacts.push_back(wl.contacts);
      stiff.push_back(wl.stiffness_sum);
      temp.push_back(wl.temperature ? *wl.temperature : std::numeric_limits<double>::quiet_NaN());
      heat.push_back(wl.heat_flow);
      moved.push_back(wl.moved_since_build);
    }
    w.group("/walls");
    w.strings("/walls/name", name);
    w.small("/walls/shape", 1, nw, shape.data());
    w.small("/walls/point", 3, nw, point.data());
    w.small("/walls/direction", 3, nw, dir.data());
    w.small("/walls/velocity", 3, nw, vel.data());
    w.small("/walls/radius", 1, nw, radius.data());
    w.small("/walls/radial_velocity", 1, nw, rvel.data());
    w.small("/walls/fric", 1, nw, fric.data());
    w.small("/walls/force", 3, nw, force.data());
    w.small("/walls/normal_force", 1, nw, normal.data());
    w.small("/walls/contacts", 1, nw, contacts.data());
    w.small("/walls/stiffness_sum", 1, nw, stiff.data());
    w.small("/walls/temperature", 1, nw, temp.data());
    w.small("/walls/heat_flow", 1, nw, heat.data());
    w.small("/walls/moved_since_build", 1, nw, moved.data());
  }

  // The clock, counters, RNG seed and cell grid.
  {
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
    const auto [bt, bs] = e.broken_bonds();
    const std::int64_t broken[2] = {c.sum(bt), c.sum(bs)};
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

  // The scenario's position and the configuration.
  {
    std::vector<std::string> names;
    std::vector<double> values;
    for (const auto& [k, v] : meta.state.values) {
      names.push_back(k);
      values.push_back(v);
    }
    w.group("/scenario");
    w.strings("/scenario/name", names);
    w.small("/scenario/value", 1, values.size(), values.data());
    w.group("/config");
    w.text("/config/resolved", meta.config_toml);
  }

  w.attr("format", std::string(kFormat));
  w.attr("layout_version", static_cast<std::int32_t>(kCheckpointLayoutVersion));
  w.attr("rockdem_version", std::string(kVersion));
  w.attr("git_revision", std::string(kGitRevision));
  w.attr("created", utc_now());
  w.attr("scenario", meta.scenario);
  w.attr("step", static_cast<std::int64_t>(e.step_index()));
  w.attr("time", e.time());
  w.attr("particles", static_cast<std::int64_t>(pb.total));
  w.attr("contacts", static_cast<std::int64_t>(c.sum(static_cast<long>(h.entries.size()))));
  w.attr("walls", static_cast<std::int64_t>(e.walls().size()));
  w.attr("ranks", static_cast<std::int32_t>(c.size));
  w.attr("checksum", std::string(kChecksumNote));
  {
    long nb = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto [b0, b1] = bond_range(h, ord[k]);
      nb += b1 - b0;
    }
    w.attr("bonds", static_cast<std::int64_t>(c.sum(nb)));
  }
  w.close();
}

// ---------------------------------------------------------------------------------------
// Reading. Every read is checked against the dataset's crc32 attribute; every failure is a
// CheckpointError naming the file, raised on all ranks together.

std::string type_name(hid_t t) {
  switch (H5Tget_class(t)) {
    case H5T_FLOAT: return fmt::format("float{}", 8 * H5Tget_size(t));
    case H5T_INTEGER:
      return fmt::format("{}int{}", H5Tget_sign(t) == H5T_SGN_NONE ? "u" : "", 8 * H5Tget_size(t));
    case H5T_STRING: return "string";
    default: return "other";
  }
}

class Reader {
 public:
  Reader(const Comm& c, std::string path) : quiet_(), c_(c), path_(std::move(path)) {
    agree(c_, error_of([&] { open(); }), true);
  }

  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& msg) const {
    throw CheckpointError(fmt::format("checkpoint {}: {}", path_, msg));
  }

  bool has(const std::string& name) const {
    // Each component must exist before H5Lexists may be asked about the next one.
    std::string part;
    std::stringstream ss(name.substr(1));
    std::string so_far;
    while (std::getline(ss, part, '/')) {
      so_far += "/" + part;
      if (H5Lexists(file_, so_far.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
  }

  struct Shape {
    std::vector<hsize_t> dims;  // empty for a scalar
    std::string type;
    hsize_t rows() const { return dims.empty() ? 1 : dims[0]; }
  };

  Shape shape(const std::string& name) const {
    Shape s;
    agree(c_, error_of([&] { s = shape_local(name); }), true);
    return s;
  }

  // Collective: rows [offset, offset + count) of a global array of `total` rows (every rank
  // passes its own block; the blocks tile [0, total) in rank order).
  template <class T>
  std::vector<T> rows(const std::string& name, int comps, hsize_t offset, hsize_t count, hsize_t total) {
    std::vector<T> out(count * static_cast<hsize_t>(comps));
    std::uint32_t stored = 0;
    agree(c_, error_of([&] { stored = read_typed<T>(name, comps, offset, count, total, out.data()); }), true);
    const std::uint64_t bytes = out.size() * sizeof(T);
    const std::uint32_t crc = crc32_across_ranks(c_, crc32_bytes(0, out.data(), bytes), bytes);
    if (crc != stored) fail(mismatch(name, stored, crc));
    return out;
  }

  // Every rank reads the whole (small) dataset; `rows` = expected rows (nullopt: any).
  template <class T>
  std::vector<T> all(const std::string& name, int comps, std::optional<hsize_t> rows = std::nullopt) {
    std::vector<T> out;
    agree(c_, error_of([&] {
            const Shape s = shape_local(name);
            const hsize_t n = s.rows();
            if (rows && n != *rows) fail(fmt::format("dataset {} has {} rows, expected {}", name, n, *rows));
            out.resize(n * static_cast<hsize_t>(comps));
            const std::uint32_t stored = read_typed<T>(name, comps, 0, n, n, out.data());
            const std::uint32_t crc = crc32_bytes(0, out.data(), out.size() * sizeof(T));
            if (crc != stored) fail(mismatch(name, stored, crc));
          }),
          true);
    return out;
  }
  template <class T>
  T scalar(const std::string& name) {
    return all<T>(name, 1, 1)[0];
  }

  std::vector<std::string> strings(const std::string& name, std::optional<hsize_t> rows = std::nullopt) {
    std::vector<std::string> out;
    agree(c_, error_of([&] {
            Handle d = open_dataset(name);
            Handle t(check(H5Dget_type(d), "reading " + name), H5Tclose);
            if (H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) != 0)
              fail(fmt::format("dataset {} is not a fixed-length string", name));
            const std::size_t len = H5Tget_size(t);
            const Shape s = shape_local(name);
            const hsize_t n = s.rows();
            if (rows && n != *rows) fail(fmt::format("dataset {} has {} rows, expected {}", name, n, *rows));
            std::vector<char> buf(len * n);
            if (n > 0) check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "reading " + name);
            const std::uint32_t crc = crc32_bytes(0, buf.data(), buf.size());
            const std::uint32_t stored = stored_crc(d, name);
            if (crc != stored) fail(mismatch(name, stored, crc));
            for (hsize_t k = 0; k < n; ++k) {
              const char* s0 = &buf[k * len];
              out.emplace_back(s0, strnlen(s0, len));
            }
          }),
          true);
    return out;
  }
  std::string text(const std::string& name) {
    const auto v = strings(name, 1);
    return v[0];
  }

  // Collective: read this rank's block of any dataset as stored and check its crc32.
  void verify(const std::string& name) {
    std::uint32_t stored = 0, local = 0;
    std::uint64_t bytes = 0;
    agree(c_, error_of([&] {
            Handle d = open_dataset(name);
            Handle t(check(H5Dget_type(d), "reading " + name), H5Tclose);
            const std::size_t esize = H5Tget_size(t);
            Handle fspace(check(H5Dget_space(d), "reading " + name), H5Sclose);
            const int nd = H5Sget_simple_extent_ndims(fspace);
            std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(nd, 0)));
            if (nd > 0) H5Sget_simple_extent_dims(fspace, dims.data(), nullptr);
            const hsize_t rows = dims.empty() ? 1 : dims[0];
            hsize_t per_row = 1;
            for (std::size_t k = 1; k < dims.size(); ++k) per_row *= dims[k];
            const hsize_t lo = rows * static_cast<hsize_t>(c_.rank) / c_.size;
            const hsize_t hi = rows * static_cast<hsize_t>(c_.rank + 1) / c_.size;
            stored = stored_crc(d, name);
            // Bounded memory: read the block in pieces of about 64 MiB.
            const hsize_t piece = std::max<hsize_t>(1, (64u << 20) / std::max<hsize_t>(1, per_row * esize));
            std::vector<char> buf;
            for (hsize_t r0 = lo; r0 < hi; r0 += piece) {
              const hsize_t nr = std::min(piece, hi - r0);
              buf.resize(nr * per_row * esize);
              if (dims.empty()) {
                check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "reading " + name);
              } else {
                std::vector<hsize_t> start(dims.size(), 0), cnt = dims;
                start[0] = r0;
                cnt[0] = nr;
                check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr),
                      "reading " + name);
                Handle mspace(check(H5Screate_simple(nd, cnt.data(), nullptr), "reading " + name), H5Sclose);
                check(H5Dread(d, t, mspace, fspace, H5P_DEFAULT, buf.data()), "reading " + name);
              }
              local = crc32_bytes(local, buf.data(), buf.size());
              bytes += buf.size();
            }
          }),
          true);
    const std::uint32_t crc = crc32_across_ranks(c_, local, bytes);
    if (crc != stored) fail(mismatch(name, stored, crc));
  }

  template <class T>
  std::optional<T> attr(const char* name) const {
    if (H5Aexists(file_, name) <= 0) return std::nullopt;
    Handle a(H5Aopen(file_, name, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) return std::nullopt;
    Handle t(H5Aget_type(a), H5Tclose);
    if (!t.valid() || H5Tget_class(t) != H5Tget_class(h5::types<T>().second)) return std::nullopt;
    T v{};
    if (H5Aread(a, h5::types<T>().first, &v) < 0) return std::nullopt;
    return v;
  }
  std::optional<std::string> attr_string(const char* name) const {
    if (H5Aexists(file_, name) <= 0) return std::nullopt;
    Handle a(H5Aopen(file_, name, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) return std::nullopt;
    Handle t(H5Aget_type(a), H5Tclose);
    if (!t.valid() || H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) != 0) return std::nullopt;
    std::string v(H5Tget_size(t), '\0');
    if (H5Aread(a, t, v.data()) < 0) return std::nullopt;
    v.resize(strnlen(v.c_str(), v.size()));
    return v;
  }

  // Members of a group (datasets and subgroups), in name order.
  std::vector<std::string> members(const std::string& group) const {
    std::vector<std::string> out;
    agree(c_, error_of([&] {
            h5::QuietErrors quiet;
            if (!has(group)) return;
            Handle g(check(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), "opening " + group), H5Gclose);
            H5G_info_t info;
            check(H5Gget_info(g, &info), "listing " + group);
            for (hsize_t k = 0; k < info.nlinks; ++k) {
              const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
              if (len < 0) fail_h5("listing " + group);
              std::string s(static_cast<std::size_t>(len) + 1, '\0');
              H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size(), H5P_DEFAULT);
              s.resize(static_cast<std::size_t>(len));
              out.push_back(s);
            }
          }),
          true);
    return out;
  }

  CheckpointDataset describe(const std::string& name) const {
    CheckpointDataset ds;
    ds.name = name;
    agree(c_, error_of([&] {
            const Shape s = shape_local(name);
            ds.dims.assign(s.dims.begin(), s.dims.end());
            ds.type = s.type;
            Handle d = open_dataset(name);
            ds.crc = stored_crc(d, name);
            const haddr_t off = H5Dget_offset(d);
            ds.offset = off == HADDR_UNDEF ? 0 : static_cast<std::uint64_t>(off);
          }),
          true);
    return ds;
  }

 private:
  void open() {
    std::error_code ec;
    if (!fs::exists(path_, ec)) fail("no such file");
    if (!fs::is_regular_file(path_, ec)) fail("not a regular file");
    const auto size = fs::file_size(path_, ec);
    if (ec) fail(fmt::format("cannot read the file size ({})", ec.message()));
    if (size == 0) fail("the file is empty (truncated)");
    h5::QuietErrors quiet;
    if (H5Fis_hdf5(path_.c_str()) <= 0) fail("not an HDF5 file (truncated or corrupt?)");
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (!fapl.valid() || H5Pset_fapl_mpio(fapl, c_.comm, MPI_INFO_NULL) < 0) fail_h5("setting up MPI-IO");
    const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, fapl);
    if (f < 0) {
      const std::string cause = h5::innermost_error();
      if (cause.find("truncated") != std::string::npos)
        fail(fmt::format("the file is truncated ({}): an incomplete write or a cut copy", cause));
      fail(fmt::format("cannot be opened as HDF5 ({}): the file is corrupt", cause));
    }
    file_ = Handle(f, H5Fclose);
    const auto format = attr_string("format");
    if (!format || *format != kFormat) fail("not a rockdem checkpoint (its root has no format = \"rockdem checkpoint\")");
    const auto layout = attr<std::int32_t>("layout_version");
    if (!layout) fail("no layout_version attribute: not a complete rockdem checkpoint");
    if (*layout != kCheckpointLayoutVersion) {
      const auto ver = attr_string("rockdem_version").value_or("?");
      const auto git = attr_string("git_revision").value_or("?");
      fail(fmt::format("layout version {} (written by rockdem {}, git {}); this rockdem {} reads layout version {} "
                       "only",
                       *layout, ver, git, kVersion, kCheckpointLayoutVersion));
    }
  }

  [[noreturn]] void fail_h5(const std::string& what) const {
    const std::string cause = h5::innermost_error();
    fail(fmt::format("{} failed{}{} (the file is corrupt or incomplete)", what, cause.empty() ? "" : ": ", cause));
  }
  hid_t check(hid_t id, const std::string& what) const {
    if (id < 0) fail_h5(what);
    return id;
  }

  Handle open_dataset(const std::string& name) const {
    h5::QuietErrors quiet;
    if (!has(name)) fail(fmt::format("dataset {} is missing", name));
    return Handle(check(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), "opening " + name), H5Dclose);
  }

  Shape shape_local(const std::string& name) const {
    h5::QuietErrors quiet;
    Shape s;
    Handle d = open_dataset(name);
    Handle sp(check(H5Dget_space(d), "reading the shape of " + name), H5Sclose);
    const int nd = H5Sget_simple_extent_ndims(sp);
    if (nd < 0) fail_h5("reading the shape of " + name);
    s.dims.resize(static_cast<std::size_t>(nd));
    if (nd > 0) H5Sget_simple_extent_dims(sp, s.dims.data(), nullptr);
    Handle t(check(H5Dget_type(d), "reading the type of " + name), H5Tclose);
    s.type = type_name(t);
    return s;
  }

  std::uint32_t stored_crc(hid_t d, const std::string& name) const {
    if (H5Aexists(d, "crc32") <= 0) fail(fmt::format("dataset {} has no crc32 attribute", name));
    Handle a(check(H5Aopen(d, "crc32", H5P_DEFAULT), "reading the crc32 of " + name), H5Aclose);
    std::uint32_t v = 0;
    check(H5Aread(a, H5T_NATIVE_UINT32, &v), "reading the crc32 of " + name);
    return v;
  }

  static std::string mismatch(const std::string& name, std::uint32_t stored, std::uint32_t crc) {
    return fmt::format("checksum mismatch in {} (stored crc32 {:08x}, computed {:08x}): the file is corrupt", name,
                       stored, crc);
  }

  // Rows [offset, offset + count) into `out`, after checking type and shape; returns the
  // stored crc32 of the whole dataset.
  template <class T>
  std::uint32_t read_typed(const std::string& name, int comps, hsize_t offset, hsize_t count, hsize_t total,
                           T* out) const {
    h5::QuietErrors quiet;
    const auto [mem, disk] = h5::types<T>();
    Handle d = open_dataset(name);
    Handle t(check(H5Dget_type(d), "reading " + name), H5Tclose);
    if (H5Tequal(t, disk) <= 0) {
      Handle want(H5Tcopy(disk), H5Tclose);
      fail(fmt::format("dataset {} is {}, expected {}", name, type_name(t), type_name(want)));
    }
    Handle fspace(check(H5Dget_space(d), "reading " + name), H5Sclose);
    const int nd = H5Sget_simple_extent_ndims(fspace);
    std::array<hsize_t, 2> dims{0, 0};
    if (nd > 0 && nd <= 2) H5Sget_simple_extent_dims(fspace, dims.data(), nullptr);
    const bool scalar = nd == 0;
    const hsize_t rows = scalar ? 1 : dims[0];
    const bool shape_ok = scalar ? (comps == 1 && total == 1) : (nd == (comps == 1 ? 1 : 2) && (comps == 1 || dims[1] == static_cast<hsize_t>(comps)));
    if (!shape_ok || rows != total)
      fail(fmt::format("dataset {} has shape {}, expected {} rows of {}", name,
                       scalar ? std::string("scalar") : fmt::format("{} x {}", dims[0], nd == 2 ? dims[1] : 1), total,
                       comps));
    if (count > 0) {
      if (scalar) {
        check(H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), "reading " + name);
      } else {
        const std::array<hsize_t, 2> start{offset, 0}, cnt{count, static_cast<hsize_t>(comps)};
        check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr),
              "reading " + name);
        Handle mspace(check(H5Screate_simple(nd, cnt.data(), nullptr), "reading " + name), H5Sclose);
        check(H5Dread(d, mem, mspace, fspace, H5P_DEFAULT, out), "reading " + name);
      }
    }
    return stored_crc(d, name);
  }

  h5::QuietErrors quiet_;  // first member: silent for the reader's whole life
  Comm c_;
  std::string path_;
  Handle file_;
};

struct Walls {
  std::vector<std::string> name;
  std::vector<std::int32_t> shape;
  std::vector<double> point, dir, vel, radius, rvel, fric, force, normal, stiff, temp, heat, moved;
  std::vector<std::int64_t> contacts;
  std::size_t size() const { return name.size(); }
};

Walls read_walls(Reader& r) {
  Walls w;
  w.name = r.strings("/walls/name");
  const hsize_t n = w.name.size();
  w.shape = r.all<std::int32_t>("/walls/shape", 1, n);
  w.point = r.all<double>("/walls/point", 3, n);
  w.dir = r.all<double>("/walls/direction", 3, n);
  w.vel = r.all<double>("/walls/velocity", 3, n);
  w.radius = r.all<double>("/walls/radius", 1, n);
  w.rvel = r.all<double>("/walls/radial_velocity", 1, n);
  w.fric = r.all<double>("/walls/fric", 1, n);
  w.force = r.all<double>("/walls/force", 3, n);
  w.normal = r.all<double>("/walls/normal_force", 1, n);
  w.contacts = r.all<std::int64_t>("/walls/contacts", 1, n);
  w.stiff = r.all<double>("/walls/stiffness_sum", 1, n);
  w.temp = r.all<double>("/walls/temperature", 1, n);
  w.heat = r.all<double>("/walls/heat_flow", 1, n);
  w.moved = r.all<double>("/walls/moved_since_build", 1, n);
  return w;
}

Vec3 row3(const std::vector<double>& v, std::size_t k) { return {v[3 * k], v[3 * k + 1], v[3 * k + 2]}; }

ScenarioState read_scenario(Reader& r) {
  ScenarioState s;
  const auto names = r.strings("/scenario/name");
  const auto values = r.all<double>("/scenario/value", 1, names.size());
  for (std::size_t k = 0; k < names.size(); ++k) s.values[names[k]] = values[k];
  return s;
}

const char* kGroups[] = {"/particles", "/contacts", "/bonds", "/walls", "/engine", "/decomposition", "/scenario",
                         "/config"};

// ---------------------------------------------------------------------------------------
// Configuration comparison.

// A value as text: numbers in their shortest exact form (so equal text = equal value).
std::string value_text(const toml::node& n) {
  if (const auto d = n.value_exact<double>()) return fmt::format("{}", *d);
  if (const auto i = n.value_exact<std::int64_t>()) return fmt::format("{}", *i);
  if (const auto b = n.value_exact<bool>()) return *b ? "true" : "false";
  if (const auto s = n.value_exact<std::string>()) return fmt::format("\"{}\"", *s);
  if (const auto* a = n.as_array()) {
    std::vector<std::string> parts;
    for (const auto& x : *a) parts.push_back(value_text(x));
    return fmt::format("[{}]", fmt::join(parts, ", "));
  }
  std::ostringstream ss;
  n.visit([&](const auto& x) { ss << x; });
  return ss.str();
}

void flatten(const toml::table& t, const std::string& prefix, std::map<std::string, std::string>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table())
      flatten(*sub, key, out);
    else
      out[key] = value_text(v);
  }
}

std::map<std::string, std::string> flat_toml(const std::string& path, const std::string& text, const char* which) {
  std::map<std::string, std::string> out;
  try {
    flatten(toml::parse(text), "", out);
  } catch (const toml::parse_error& e) {
    throw CheckpointError(fmt::format("checkpoint {}: the {} configuration is not valid TOML: {}", path, which,
                                      std::string(e.description())));
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------

CheckpointWriteReport write_checkpoint(Engine& e, const CheckpointMeta& meta, const std::string& path, bool fsync) {
  static int writes = 0;  // this process's writes, for the test hook
  ++writes;
  const char* hook = std::getenv("ROCKDEM_TEST_KILL_DURING_CHECKPOINT");
  const bool kill = hook && std::atoi(hook) == writes;

  const Comm& c = e.comm();
  CheckpointWriteReport rep;
  rep.path = path;
  const auto t0 = Clock::now();
  const std::string tmp = path + ".tmp";
  if (c.root()) {
    std::error_code ec;
    fs::remove(tmp, ec);  // a stale one from a killed run
  }

  const ContactHistory hist = e.current_history();
  const GidBlock blk = by_gid(c, e.particles(), hist);
  rep.gather_seconds = seconds_since(t0);

  auto t = Clock::now();
  {
    std::string err = error_of([&] {
      h5::QuietErrors quiet;
      write_file(e, meta, blk, tmp, kill);
    });
    agree(c, err, false);
  }
  rep.write_seconds = seconds_since(t);

  // Re-open the closed file and check every dataset against its checksum.
  t = Clock::now();
  try {
    Reader r(c, tmp);
    for (const char* g : kGroups)
      for (const std::string& m : r.members(g)) r.verify(std::string(g) + "/" + m);
  } catch (const CheckpointError& ex) {
    if (c.root()) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
    throw std::runtime_error(fmt::format("checkpoint {}: verification after writing failed: {}", path, ex.what()));
  }
  rep.verify_seconds = seconds_since(t);

  // Durable, then atomically in place.
  t = Clock::now();
  std::string err;
  if (c.root()) {
    err = error_of([&] {
      if (fsync) {
        const int fd = ::open(tmp.c_str(), O_RDONLY);
        if (fd < 0 || ::fsync(fd) != 0) {
          if (fd >= 0) ::close(fd);
          throw std::runtime_error(fmt::format("checkpoint {}: fsync of {} failed: {}", path, tmp, std::strerror(errno)));
        }
        ::close(fd);
      }
      std::error_code ec;
      fs::rename(tmp, path, ec);
      if (ec) throw std::runtime_error(fmt::format("checkpoint {}: renaming {} failed: {}", path, tmp, ec.message()));
      if (fsync) {
        const std::string dir = fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
        const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
        if (fd >= 0) {
          ::fsync(fd);
          ::close(fd);
        }
      }
      rep.bytes = fs::file_size(path);
    });
  }
  agree(c, err, false);
  MPI_Bcast(&rep.bytes, 1, MPI_UINT64_T, 0, c.comm);
  rep.sync_seconds = seconds_since(t);
  rep.seconds = seconds_since(t0);
  // The restart rebuilds on its first step; so must this run, to continue identically.
  e.request_rebuild();
  return rep;
}

CheckpointSummary read_checkpoint_summary(const Comm& comm, const std::string& path, bool verify_all) {
  Reader r(comm, path);
  CheckpointSummary s;
  s.path = path;
  s.layout_version = kCheckpointLayoutVersion;
  s.code_version = r.attr_string("rockdem_version").value_or("?");
  s.git_revision = r.attr_string("git_revision").value_or("?");
  s.created = r.attr_string("created").value_or("?");
  s.scenario = r.attr_string("scenario").value_or("?");
  s.ranks = r.scalar<std::int32_t>("/decomposition/ranks");
  s.step = static_cast<long>(r.scalar<std::int64_t>("/engine/step"));
  s.time = r.scalar<double>("/engine/time");
  s.dt = r.scalar<double>("/engine/dt");
  s.seed = r.scalar<std::uint64_t>("/engine/seed");
  s.particles = static_cast<long>(r.shape("/particles/gid").rows());
  s.contacts = static_cast<long>(r.shape("/contacts/partner").rows());
  s.bonds = static_cast<long>(r.shape("/bonds/partner").rows());
  const Walls w = read_walls(r);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Vec3 p = row3(w.point, k), d = row3(w.dir, k), v = row3(w.vel, k), f = row3(w.force, k);
    std::string geo = w.shape[k] == 0
                          ? fmt::format("point ({:.6g}, {:.6g}, {:.6g}) normal ({:.3g}, {:.3g}, {:.3g}) velocity "
                                        "({:.4g}, {:.4g}, {:.4g}) m/s",
                                        p.x(), p.y(), p.z(), d.x(), d.y(), d.z(), v.x(), v.y(), v.z())
                          : fmt::format("axis ({:.3g}, {:.3g}, {:.3g}) radius {:.6g} m radial velocity {:.4g} m/s",
                                        d.x(), d.y(), d.z(), w.radius[k], w.rvel[k]);
    s.walls.push_back(fmt::format("{} ({}): {}, fric {:.3g}; load: normal {:.6g} N, force ({:.4g}, {:.4g}, {:.4g}) N, "
                                  "{} contacts{}",
                                  w.name[k], shape_name(w.shape[k]), geo, w.fric[k], w.normal[k], f.x(), f.y(), f.z(),
                                  w.contacts[k],
                                  std::isnan(w.temp[k]) ? std::string() : fmt::format(", T = {:.6g} K", w.temp[k])));
  }
  s.state = read_scenario(r);
  s.config_toml = r.text("/config/resolved");
  for (const char* g : kGroups)
    for (const std::string& m : r.members(g)) {
      const std::string name = std::string(g) + "/" + m;
      if (verify_all) r.verify(name);
      s.datasets.push_back(r.describe(name));
    }
  s.verified = verify_all;
  if (comm.root()) {
    std::error_code ec;
    s.file_bytes = fs::file_size(path, ec);
  }
  MPI_Bcast(&s.file_bytes, 1, MPI_UINT64_T, 0, comm.comm);
  return s;
}

RestoreReport restore_checkpoint(Engine& e, const std::string& path) {
  const Comm& c = e.comm();
  const auto t0 = Clock::now();
  if (e.particles().size() != 0) throw std::logic_error("restore_checkpoint: the engine already has particles");
  Reader r(c, path);
  RestoreReport rep;
  rep.meta.scenario = r.attr_string("scenario").value_or("");
  rep.meta.config_toml = r.text("/config/resolved");
  rep.meta.seed = r.scalar<std::uint64_t>("/engine/seed");
  rep.meta.state = read_scenario(r);
  const double time = r.scalar<double>("/engine/time");
  const double dt = r.scalar<double>("/engine/dt");
  const long step = static_cast<long>(r.scalar<std::int64_t>("/engine/step"));
  const auto counters = r.all<std::int64_t>("/engine/counters", 1, 4);
  const auto domain = r.all<double>("/engine/domain", 3, 2);
  const auto broken = r.all<std::int64_t>("/engine/broken_bonds", 1, 2);
  const auto owners32 = r.all<std::int32_t>("/decomposition/owner_map", 1);
  const int ranks = r.scalar<std::int32_t>("/decomposition/ranks");
  const Walls w = read_walls(r);

  // The walls of this run must be those of the checkpoint (same names and shapes, in order).
  auto& walls = e.walls();
  if (walls.size() != w.size())
    r.fail(fmt::format("it has {} walls, this run has {}", w.size(), walls.size()));
  for (std::size_t k = 0; k < w.size(); ++k)
    if (walls[k].name != w.name[k] || shape_code(walls[k]) != w.shape[k])
      r.fail(fmt::format("wall {} is '{}' ({}) in the checkpoint but '{}' ({}) in this run", k, w.name[k],
                         shape_name(w.shape[k]), walls[k].name, shape_name(shape_code(walls[k]))));

  // Particles: this rank's contiguous block of rows.
  const auto fields_in_file = r.members("/particles");
  std::vector<std::string> expected;
  for (const FieldInfo& fi : field_table())
    if (fi.persist) expected.emplace_back(fi.name);
  for (const auto& f : expected)
    if (std::find(fields_in_file.begin(), fields_in_file.end(), f) == fields_in_file.end())
      r.fail(fmt::format("particle field /particles/{} is missing (written by a version without it)", f));
  for (const auto& f : fields_in_file)
    if (std::find(expected.begin(), expected.end(), f) == expected.end())
      r.fail(fmt::format("particle field /particles/{} is unknown to this version", f));
  const hsize_t N = r.shape("/particles/gid").rows();
  const hsize_t lo = N * static_cast<hsize_t>(c.rank) / c.size, hi = N * static_cast<hsize_t>(c.rank + 1) / c.size;
  const hsize_t n = hi - lo;
  ParticleStore& p = e.particles();
  p.resize(n);
  p.n_owned = n;
  for (const FieldInfo& fi : field_table()) {
    if (!fi.persist) continue;
    std::visit(
        [&](auto mem) {
          auto& arr = p.*mem;
          using T = typename std::decay_t<decltype(arr)>::value_type;
          const std::string name = fmt::format("/particles/{}", fi.name);
          if constexpr (std::is_same_v<T, Vec3>) {
            const auto v = r.rows<double>(name, 3, lo, n, N);
            for (hsize_t k = 0; k < n; ++k) arr[k] = row3(v, k);
          } else {
            auto v = r.rows<T>(name, 1, lo, n, N);
            std::copy(v.begin(), v.end(), arr.begin());
          }
        },
        fi.member);
  }
  for (hsize_t k = 0; k < n; ++k) p.x_build[k] = p.x[k];
  {
    bool sorted = true;
    for (hsize_t k = 1; k < n; ++k) sorted = sorted && p.gid[k - 1] < p.gid[k];
    if (c.any(!sorted)) r.fail("/particles/gid is not strictly increasing (duplicate or unsorted ids)");
  }

  // History and bonds of those particles: per-particle counts, then their entry blocks.
  ContactHistory h;
  auto csr = [&](const std::string& group, std::vector<std::uint32_t>& offset, hsize_t& off, hsize_t& cnt,
                 hsize_t& total) {
    const auto count = r.rows<std::uint32_t>(group + "/count", 1, lo, n, N);
    offset.assign(1, 0);
    for (std::uint32_t k : count) offset.push_back(offset.back() + k);
    cnt = offset.back();
    off = static_cast<hsize_t>(c.exscan(static_cast<long>(cnt)));
    total = r.shape(group + "/partner").rows();
    if (c.sum(static_cast<long>(cnt)) != static_cast<long>(total))
      r.fail(fmt::format("{}/count does not add up to the rows of {}/partner", group, group));
  };
  {
    hsize_t off = 0, cnt = 0, total = 0;
    csr("/contacts", h.offset, off, cnt, total);
    const auto partner = r.rows<std::int64_t>("/contacts/partner", 1, off, cnt, total);
    const auto fs_ = r.rows<double>("/contacts/shear_force", 3, off, cnt, total);
    const auto fn = r.rows<double>("/contacts/normal_force", 1, off, cnt, total);
    h.entries.resize(cnt);
    for (hsize_t k = 0; k < cnt; ++k) h.entries[k] = {partner[k], ContactState{row3(fs_, k), fn[k]}};
  }
  {
    hsize_t off = 0, cnt = 0, total = 0;
    csr("/bonds", h.bond_offset, off, cnt, total);
    const auto partner = r.rows<std::int64_t>("/bonds/partner", 1, off, cnt, total);
    h.bonds.resize(cnt);
    for (hsize_t k = 0; k < cnt; ++k) h.bonds[k].partner = partner[k];
    auto vec = [&](const char* name, Vec3 BondState::*m) {
      const auto v = r.rows<double>(fmt::format("/bonds/{}", name), 3, off, cnt, total);
      for (hsize_t k = 0; k < cnt; ++k) h.bonds[k].state.*m = row3(v, k);
    };
    auto real = [&](const char* name, double BondState::*m) {
      const auto v = r.rows<double>(fmt::format("/bonds/{}", name), 1, off, cnt, total);
      for (hsize_t k = 0; k < cnt; ++k) h.bonds[k].state.*m = v[k];
    };
    vec("shear_force", &BondState::fs);
    vec("twist_moment", &BondState::mt);
    vec("bend_moment", &BondState::mb);
    real("normal_force", &BondState::fn);
    real("radius", &BondState::radius);
    real("kn", &BondState::kn);
    real("ks", &BondState::ks);
    real("tensile_strength", &BondState::ten);
    real("cohesion", &BondState::coh);
    const auto status = r.rows<std::uint8_t>("/bonds/status", 1, off, cnt, total);
    for (hsize_t k = 0; k < cnt; ++k) h.bonds[k].state.status = static_cast<BondStatus>(status[k]);
  }

  // Walls, domain, clock and partition.
  for (std::size_t k = 0; k < w.size(); ++k) {
    Wall& wl = walls[k];
    apply_wall_row(wl, {w.shape[k], row3(w.point, k), row3(w.dir, k), row3(w.vel, k), w.radius[k], w.rvel[k]});
    wl.fric = w.fric[k];
    wl.force = row3(w.force, k);
    wl.normal_force = w.normal[k];
    wl.contacts = static_cast<long>(w.contacts[k]);
    wl.stiffness_sum = w.stiff[k];
    wl.temperature = std::isnan(w.temp[k]) ? std::nullopt : std::optional<double>(w.temp[k]);
    wl.heat_flow = w.heat[k];
    wl.moved_since_build = w.moved[k];
  }
  e.settings().domain = Box{row3(domain, 0), row3(domain, 1)};
  EngineCounters cnt;
  cnt.rebuilds = counters[0];
  cnt.dangerous = counters[1];
  cnt.repartitions = counters[2];
  cnt.migrated = c.root() ? counters[3] : 0;  // a per-rank count, reported as the sum over ranks
  const std::vector<int> owners(owners32.begin(), owners32.end());
  const bool same_ranks = ranks == c.size;
  e.restore(std::move(h), time, step, dt, cnt, same_ranks ? &owners : nullptr);
  e.set_broken_bonds(c.root() ? broken[0] : 0, c.root() ? broken[1] : 0);  // totals, as sums over ranks

  rep.step = step;
  rep.time = time;
  rep.particles = static_cast<long>(N);
  rep.ranks_written = ranks;
  rep.same_partition = same_ranks && e.decomposition().owner_map() == owners;
  if (c.root()) {
    std::error_code ec;
    rep.bytes = fs::file_size(path, ec);
  }
  MPI_Bcast(&rep.bytes, 1, MPI_UINT64_T, 0, c.comm);
  rep.seconds = seconds_since(t0);
  return rep;
}

const std::vector<std::string>& restart_overridable_keys() {
  static const std::vector<std::string> keys{"run.output",          "output.*",          "checkpoint.*",
                                             "pack.settle_steps_max", "pack.servo_steps_max"};
  return keys;
}

bool restart_key_overridable(std::string_view key) {
  for (const std::string& k : restart_overridable_keys()) {
    if (k.size() > 2 && k.ends_with(".*")) {
      const std::string_view table(k.data(), k.size() - 1);  // "output."
      if (key.starts_with(table)) return true;
    } else if (key == k) {
      return true;
    }
  }
  return false;
}

void check_restart_config(const std::string& path, const std::string& checkpoint_toml,
                          const std::string& restart_toml) {
  const auto saved = flat_toml(path, checkpoint_toml, "checkpoint's");
  const auto now = flat_toml(path, restart_toml, "restart's");
  std::vector<std::string> lines;
  for (const auto& [k, v] : saved) {
    if (restart_key_overridable(k)) continue;
    const auto it = now.find(k);
    if (it == now.end())
      lines.push_back(fmt::format("  {}: {} in the checkpoint, not used by this run", k, v));
    else if (it->second != v)
      lines.push_back(fmt::format("  {}: {} in the checkpoint, {} now", k, v, it->second));
  }
  for (const auto& [k, v] : now)
    if (!restart_key_overridable(k) && !saved.count(k))
      lines.push_back(fmt::format("  {}: not in the checkpoint's configuration, {} now", k, v));
  if (lines.empty()) return;
  std::string allowed;
  for (const auto& k : restart_overridable_keys()) allowed += (allowed.empty() ? "" : ", ") + k;
  throw CheckpointError(fmt::format("checkpoint {}: the configuration conflicts with the checkpoint's "
                                    "(a restart may change only {}):\n{}",
                                    path, allowed, fmt::join(lines, "\n")));
}

std::string checkpoint_file_name(long step) { return fmt::format("checkpoint_{:010d}.h5", step); }

std::vector<std::pair<long, std::string>> list_checkpoints(const std::string& dir) {
  std::vector<std::pair<long, std::string>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  static const std::regex re(R"(checkpoint_([0-9]+)\.h5)");
  for (const auto& de : fs::directory_iterator(dir, ec)) {
    const std::string name = de.path().filename().string();
    std::smatch m;
    if (de.is_regular_file(ec) && std::regex_match(name, m, re))
      out.emplace_back(std::stol(m[1].str()), de.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string latest_checkpoint(const std::string& dir) {
  const auto all = list_checkpoints(dir);
  if (all.empty())
    throw CheckpointError(fmt::format("--restart latest: no checkpoint in {} (looked for checkpoint_<step>.h5)", dir));
  return all.back().second;
}

}  // namespace rockdem
