// The pack scenario gives the same macroscopic packing whatever the rank count.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <map>

#include <unistd.h>

#include "io/run_info.hpp"
#include "scenarios/blocks/genesis.hpp"

using namespace rockdem;

namespace {

struct Macro {
  double porosity, coordination, mean_stress;
};

Macro pack_small(const Comm& comm, const std::filesystem::path& out, std::uint64_t seed) {
  Config cfg = Config::from_string("", "<test>");
  ParticleSpec spec;
  EngineSettings es;
  es.contact.emod = 1.2e9;
  es.contact.fric = 0.0;
  es.motion.local_damping = 0.7;
  es.radius_hint = spec.radius_max;
  PackSettings ps;
  ps.size = Vec3(0.008, 0.008, 0.016);
  ps.growth_stages = 10;
  ps.stage_steps = 200;
  ps.settle_steps_max = 3000;
  ps.ratio_tol = 2e-2;
  ps.stress = 1e5;
  ps.stress_tol = 0.02;
  ps.servo_steps_max = 15000;
  ps.output_every = 1000;
  ps.progress_seconds = 1e9;
  make_output_dir(comm, out);
  Engine e(comm, es);
  Container box(e, ps.shape, ps.size, 0.0);
  e.set_domain(box.bounding_box(2.0 * spec.radius_max));
  const double s0 = box.generate(e, spec, ps.porosity, seed);
  e.initialize();
  RunContext ctx{comm, cfg, out, seed, "test"};
  PackRecorder rec(ctx, e, box);
  SnapshotSeries snaps((out / "snap").string(), "p");
  run_pack_stages(e, box, spec, ps, s0, seed, rec, snaps);
  const GlobalStats g = e.stats();
  const ContainerState cs = box.measure(e, g.ball_volume);
  return {cs.porosity, g.coordination(), cs.mean_stress()};
}

}  // namespace

TEST_CASE("packing porosity and coordination agree on 1 rank and on all ranks", "[mpi][pack]") {
  const Comm w = Comm::world();
  long pid = static_cast<long>(getpid());
  MPI_Bcast(&pid, 1, MPI_LONG, 0, w.comm);
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("rockdem_pack_ranks_" + std::to_string(pid));
  if (w.root()) std::filesystem::create_directories(out);
  w.barrier();
  std::map<int, Macro> res;
  for (int k : {1, w.size}) {
    MPI_Comm c;
    MPI_Comm_split(w.comm, w.rank < k ? 0 : MPI_UNDEFINED, w.rank, &c);
    if (c != MPI_COMM_NULL) {
      Comm sub;
      sub.comm = c;
      MPI_Comm_rank(c, &sub.rank);
      MPI_Comm_size(c, &sub.size);
      const Macro m = pack_small(sub, out / std::to_string(k), 7);
      if (sub.rank == 0) res[k] = m;
      MPI_Comm_free(&c);
    }
    w.barrier();
  }
  if (w.root()) {
    const Macro a = res[1], b = res[w.size];
    INFO("1 rank: n=" << a.porosity << " Z=" << a.coordination << "; " << w.size << " ranks: n=" << b.porosity
                      << " Z=" << b.coordination);
    // Different rank counts sum forces in different orders, so the packings differ in detail
    // like two packings of different seeds. For this ~390-particle specimen the seed-to-seed
    // standard deviation measured over seeds 1-5 (rockdem run with these settings) is 0.0023
    // in porosity and 0.09 in Z; 0.01 and 0.4 are about four standard deviations.
    CHECK(std::abs(a.porosity - b.porosity) < 0.01);
    CHECK(std::abs(a.coordination - b.coordination) < 0.4);
    // Both reach the servo target within its tolerance (2 %) plus the step-to-step jitter.
    CHECK(a.mean_stress == Approx(1e5).epsilon(0.03));
    CHECK(b.mean_stress == Approx(1e5).epsilon(0.03));
    std::filesystem::remove_all(out);
  }
}
