#include "io/mesh_vtk.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "parallel/rank_agreement.hpp"

namespace rockdem {

namespace {

// One appended array: its bytes, preceded in the file by their count as UInt64.
struct Block {
  std::vector<char> bytes;
  template <class T>
  static Block of(const std::vector<T>& v) {
    Block b;
    b.bytes.resize(v.size() * sizeof(T));
    if (!v.empty()) std::memcpy(b.bytes.data(), v.data(), b.bytes.size());
    return b;
  }
};

}  // namespace

void write_mesh_vtp(const std::string& path, const MeshWall& m) {
  const TriangleMesh& mesh = m.geometry->mesh();
  std::vector<double> pts, vel;
  pts.reserve(3 * mesh.vertices.size());
  vel.reserve(3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) {
    const Vec3 x = m.to_world(v), u = m.point_velocity(x);
    pts.insert(pts.end(), {x.x(), x.y(), x.z()});
    vel.insert(vel.end(), {u.x(), u.y(), u.z()});
  }
  std::vector<std::int64_t> conn, offs;
  conn.reserve(3 * mesh.triangles.size());
  offs.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    conn.insert(conn.end(), {t[0], t[1], t[2]});
    offs.push_back(static_cast<std::int64_t>(conn.size()));
  }
  const Block blocks[] = {Block::of(pts), Block::of(conn), Block::of(offs), Block::of(vel)};
  std::uint64_t at[4], o = 0;
  for (int k = 0; k < 4; ++k) {
    at[k] = o;
    o += sizeof(std::uint64_t) + blocks[k].bytes.size();
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("mesh file '{}': cannot be opened for writing", path));
  f << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "  <PolyData>\n"
    << fmt::format(
           "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
           "NumberOfPolys=\"{}\">\n",
           mesh.vertices.size(), mesh.triangles.size())
    << fmt::format(
           "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" "
           "offset=\"{}\"/>\n      </Points>\n",
           at[0])
    << fmt::format(
           "      <Polys>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"{}\"/>\n"
           "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{}\"/>\n      </Polys>\n",
           at[1], at[2])
    << fmt::format(
           "      <PointData Vectors=\"velocity\">\n        <DataArray type=\"Float64\" Name=\"velocity\" "
           "NumberOfComponents=\"3\" format=\"appended\" offset=\"{}\"/>\n      </PointData>\n",
           at[3])
    << "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  for (const Block& b : blocks) {
    const std::uint64_t n = b.bytes.size();
    f.write(reinterpret_cast<const char*>(&n), sizeof(n));
    f.write(b.bytes.data(), static_cast<std::streamsize>(b.bytes.size()));
  }
  f << "\n  </AppendedData>\n</VTKFile>\n";
  if (!f) throw std::runtime_error(fmt::format("mesh file '{}': write error", path));
}

MeshSeries::MeshSeries(std::string dir, std::string base) : dir_(std::move(dir)), base_(std::move(base)) {}

std::string MeshSeries::pvd_path() const { return (std::filesystem::path(dir_) / (base_ + ".pvd")).string(); }

void MeshSeries::resume(const Comm& comm, long after_step) {
  entries_.clear();
  if (!comm.root()) return;
  std::ifstream in(pvd_path());
  if (!in) return;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  static const std::regex dataset(R"re(<DataSet timestep="([^"]+)" part="0" file="(([^"]*)_([0-9]+)\.vtp)"/>)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset); it != std::sregex_iterator(); ++it) {
    const long step = std::stol((*it)[4].str());
    if ((*it)[3].str() == base_ && step <= after_step)
      entries_.push_back({step, std::stod((*it)[1].str()), (*it)[2].str()});
  }
}

std::string MeshSeries::write(const Comm& comm, const MeshWall& m, long step, double time) {
  const std::string file = fmt::format("{}_{:08d}.vtp", base_, step);
  const std::string path = (std::filesystem::path(dir_) / file).string();
  std::erase_if(entries_, [&](const Entry& e) { return e.step == step; });
  entries_.push_back({step, time, file});
  run_agreed_on_root(comm, [&] {
    std::filesystem::create_directories(dir_);
    write_mesh_vtp(path, m);
    const std::string pvd = pvd_path(), tmp = pvd + ".tmp";
    {
      std::ofstream f(tmp);
      if (!f) throw std::runtime_error(fmt::format("mesh series '{}': cannot be opened for writing", tmp));
      f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
      for (const Entry& e : entries_)
        f << fmt::format("    <DataSet timestep=\"{:.17g}\" part=\"0\" file=\"{}\"/>\n", e.time, e.file);
      f << "  </Collection>\n</VTKFile>\n";
      if (!f) throw std::runtime_error(fmt::format("mesh series '{}': write error", tmp));
    }
    std::filesystem::rename(tmp, pvd);
  });
  return path;
}

}  // namespace rockdem
