// STL files (io/stl.*): ASCII and binary round trips of a cube, and the refusal, naming the
// file, of a missing, empty, truncated, degenerate, open or non-manifold one. Also the mesh's
// VTK XML output (io/mesh_vtk.*).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>

#include "core/triangle_mesh.hpp"
#include "io/mesh_vtk.hpp"
#include "io/stl.hpp"

using namespace rockdem;
using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const fs::path d = fs::temp_directory_path() / fmt::format("rockdem_stl_test_{}", ::getpid());
  fs::create_directories(d);
  return d;
}

// A cube of side 0.02 m at (0.1, 0.2, 0.3), outward triangles.
TriangleMesh cube() {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back(Vec3(0.1, 0.2, 0.3) + 0.02 * Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

void check_cube(const TriangleMesh& m, double tol) {
  CHECK(m.vertices.size() == 8);  // welded: STL lists 36 corners
  CHECK(m.triangles.size() == 12);
  CHECK(mesh_topology(m).closed_manifold());
  INFO("volume " << mesh_volume(m));
  CHECK(mesh_volume(m) == Approx(8e-6).epsilon(tol));
  CHECK(mesh_area(m) == Approx(6 * 4e-4).epsilon(tol));
}

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

}  // namespace

TEST_CASE("STL round trip of a cube, ASCII and binary", "[stl]") {
  const fs::path d = scratch_dir();
  const TriangleMesh m = cube();
  write_stl_ascii((d / "cube_ascii.stl").string(), m);
  write_stl_binary((d / "cube_binary.stl").string(), m);
  check_cube(read_stl((d / "cube_ascii.stl").string()), 1e-12);
  // Single precision: 2^-24 of coordinates up to 0.32 m is ~1e-6 of the 0.02 m side, ~3e-6 of the volume.
  check_cube(read_stl((d / "cube_binary.stl").string()), 5e-6);
  // A binary file whose 80-byte header happens to start with "solid" is still binary.
  {
    std::fstream f(d / "cube_binary.stl", std::ios::in | std::ios::out | std::ios::binary);
    f.write("solid", 5);
  }
  check_cube(read_stl((d / "cube_binary.stl").string()), 5e-6);
  // Turned inside out, it comes back facing outwards.
  TriangleMesh inv = m;
  for (auto& t : inv.triangles) std::swap(t[1], t[2]);
  write_stl_ascii((d / "inverted.stl").string(), inv);
  CHECK(mesh_volume(read_stl((d / "inverted.stl").string())) > 0.0);
  fs::remove_all(d);
}

TEST_CASE("bad STL files are refused with a message naming the file", "[stl]") {
  const fs::path d = scratch_dir();
  const auto refused = [](const fs::path& p, const std::string& why) {
    INFO(p.string());
    CHECK_THROWS_WITH(read_stl(p.string()), Contains(p.string()) && Contains(why));
  };
  refused(d / "missing.stl", "does not exist");
  write_text(d / "empty.stl", "");
  refused(d / "empty.stl", "is empty");
  write_text(d / "nothing.stl", "solid x\nendsolid x\n");
  refused(d / "nothing.stl", "has no triangles");

  TriangleMesh m = cube();
  write_stl_binary((d / "cut.stl").string(), m);
  fs::resize_file(d / "cut.stl", 84 + 50 * 12 - 20);
  refused(d / "cut.stl", "truncated");
  write_stl_ascii((d / "cut_ascii.stl").string(), m);
  fs::resize_file(d / "cut_ascii.stl", fs::file_size(d / "cut_ascii.stl") / 2);
  refused(d / "cut_ascii.stl", "truncated");

  TriangleMesh degenerate = m;
  degenerate.triangles.push_back({0, 1, 1});
  write_stl_ascii((d / "degenerate.stl").string(), degenerate);
  refused(d / "degenerate.stl", "degenerate");

  TriangleMesh open = m;
  open.triangles.pop_back();
  write_stl_ascii((d / "open.stl").string(), open);
  refused(d / "open.stl", "not closed: 3 boundary edge(s)");
  StlOptions lax;
  lax.require_closed = false;
  CHECK(read_stl((d / "open.stl").string(), lax).triangles.size() == 11);

  TriangleMesh fin = m;  // a fin on the cube's edge 0-1: that edge has three triangles
  fin.vertices.push_back(Vec3(0.11, 0.17, 0.27));
  fin.triangles.push_back({0, 1, 8});
  write_stl_ascii((d / "fin.stl").string(), fin);
  refused(d / "fin.stl", "not manifold: 1 edge(s) shared by more than two triangles");
  fs::remove_all(d);
}

TEST_CASE("a mesh wall is written as VTK XML polydata at its pose, with a .pvd series", "[stl][vtk]") {
  const fs::path d = scratch_dir();
  MeshWall w = MeshWall::make(cube(), "cube");
  w.position = Vec3(1, 2, 3);
  MeshSeries series((d / "out").string(), "cutter");
  const std::string f0 = series.write(Comm::world(), w, 0, 0.0);
  w.move(0.0);
  const std::string f1 = series.write(Comm::world(), w, 10, 1e-3);
  std::ifstream in(f1, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(s, Contains("NumberOfPoints=\"8\"") && Contains("NumberOfPolys=\"12\""));
  // Appended block: 4 arrays, each a UInt64 count then 8 x 3 + 36 + 12 + 8 x 3 eight-byte values.
  const std::size_t data = s.find("encoding=\"raw\">") + 20;  // after the '_' that opens the block
  REQUIRE(s[data - 1] == '_');
  CHECK(s.size() > data + 4 * 8 + (24 + 36 + 12 + 24) * 8);
  double x0;
  std::memcpy(&x0, s.data() + data + 8, 8);
  CHECK(x0 == Approx(1.1));  // the first vertex in world coordinates
  std::ifstream pvd(series.pvd_path());
  const std::string p((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  CHECK_THAT(p, Contains("cutter_00000000.vtp") && Contains("cutter_00000010.vtp") && Contains("timestep=\"0.001\""));
  fs::remove_all(d);
}

TEST_CASE("a restarted .pvd series keeps the entries up to the checkpoint and goes on", "[stl][vtk]") {
  const fs::path d = scratch_dir();
  MeshWall w = MeshWall::make(cube(), "cube");
  {
    MeshSeries series((d / "out").string(), "cutter");
    for (long step : {0L, 10L, 20L}) series.write(Comm::world(), w, step, 1e-4 * static_cast<double>(step) / 3.0);
  }
  MeshSeries resumed((d / "out").string(), "cutter");
  resumed.resume(Comm::world(), 10);
  resumed.write(Comm::world(), w, 15, 5e-4);
  std::ifstream pvd(resumed.pvd_path());
  const std::string p((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  CHECK_THAT(p, Contains("cutter_00000000.vtp") && Contains("cutter_00000010.vtp") && Contains("cutter_00000015.vtp"));
  CHECK_THAT(p, !Contains("cutter_00000020.vtp"));
  // The times taken over are the written ones, to the last bit.
  CHECK_THAT(p, Contains(fmt::format("timestep=\"{:.17g}\" part=\"0\" file=\"cutter_00000010.vtp\"", 1e-3 / 3.0)));
  CHECK(p.find("cutter_00000010.vtp") < p.find("cutter_00000015.vtp"));
  fs::remove_all(d);
}
