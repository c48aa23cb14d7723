// Thermal-pipe conduction against closed-form and discrete answers (physics.md §8, §15.7
// test 5): two-ball exchange, the steady 1-D chain between two wall temperatures, the decay
// of a network eigenmode, and the stability limit of the explicit thermal step.
//
// Every ball carries kFixedVelocity, so the mechanics (which would push overlapping balls
// apart) leaves the geometry exactly as built; only Engine::thermal_step runs.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;
using rockdem::test::index_of;
using rockdem::test::sphere_mass;

namespace {

constexpr double kRho = 2650.0;
constexpr double kEta = 1.367e6;  // Pan et al. (2024) Table 5 [K/(W m)]
constexpr double kCv = 1015.0;

EngineSettings heat_settings() {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 1.0e6;
  s.contact.ks = 1.0e6;
  s.skin = 1.0e-4;
  s.dt = 1.0e-7;
  s.domain.lo = Vec3::Constant(-0.05);
  s.domain.hi = Vec3::Constant(0.05);
  s.thermal.resistance = kEta;
  s.thermal.specific_heat = kCv;
  return s;
}

std::size_t add_ball(Engine& e, GlobalId g, const Vec3& x, double r, double temp, std::uint32_t flags = 0) {
  ParticleStore& p = e.particles();
  const std::size_t i = p.add_owned(g, x, r, kRho);
  p.temp[i] = temp;
  p.flags[i] = kFixedVelocity | flags;
  return i;
}

double temp_of(const Engine& e, GlobalId g) { return e.particles().temp[index_of(e.particles(), g)]; }

// A chain of balls along z, touching with a relative overlap 1e-6 (centre distances are
// (r_i + r_j)(1 - 1e-6)). Returns the z of each centre.
std::vector<double> chain_positions(const std::vector<double>& radii, double z0) {
  std::vector<double> z(radii.size());
  z[0] = z0;
  for (std::size_t k = 1; k < radii.size(); ++k) z[k] = z[k - 1] + (radii[k - 1] + radii[k]) * (1.0 - 1e-6);
  return z;
}

}  // namespace

TEST_CASE("two balls exchange heat with Q = dT / (eta d), exactly conserved", "[heat]") {
  auto e = std::make_unique<Engine>(Comm::world(), heat_settings());
  const double r1 = 1.0e-3, r2 = 0.7e-3;
  const double d = (r1 + r2) * (1.0 - 1e-5);
  add_ball(*e, 0, Vec3::Zero(), r1, 400.0);
  add_ball(*e, 1, Vec3(d, 0, 0), r2, 300.0);
  e->initialize();
  const double m1 = sphere_mass(r1, kRho), m2 = sphere_mass(r2, kRho);
  const double e0 = kCv * (m1 * 400.0 + m2 * 300.0);
  const double dt = 0.02 * e->critical_thermal_timestep();
  e->thermal_step(dt);
  const ParticleStore& p = e->particles();
  const std::size_t a = index_of(p, 0), b = index_of(p, 1);
  // dQ_i = -dQ_j, bit for bit: one pipe, computed once, added with opposite signs.
  CHECK(p.heat[a] == -p.heat[b]);
  CHECK(p.heat[b] == Approx(100.0 / (kEta * d)).epsilon(1e-13));
  // The heat content changes by round-off only.
  const double e1 = kCv * (m1 * p.temp[a] + m2 * p.temp[b]);
  CHECK(std::abs(e1 - e0) <= 1e-14 * e0);
  // Relaxation to the mass-weighted mean; the difference decays as (1 - dt G (1/C1 + 1/C2))^n.
  const double G = 1.0 / (kEta * d);
  const double rate = G * (1.0 / (m1 * kCv) + 1.0 / (m2 * kCv));
  for (int k = 1; k < 200; ++k) e->thermal_step(dt);
  const double t_mean = (m1 * 400.0 + m2 * 300.0) / (m1 + m2);
  const double diff = temp_of(*e, 0) - temp_of(*e, 1);
  CHECK(diff == Approx(100.0 * std::pow(1.0 - dt * rate, 200)).epsilon(1e-9));
  CHECK(temp_of(*e, 0) + (temp_of(*e, 1) - temp_of(*e, 0)) * m2 / (m1 + m2) == Approx(t_mean).epsilon(1e-13));
  const ThermalStats ts = e->thermal_stats();
  CHECK(std::abs(ts.heat_content - e0) <= 1e-13 * e0);
  CHECK(ts.pipes == 1);
  CHECK(e->thermal_steps() == 200);
  CHECK(e->thermal_time() == Approx(200 * dt));
}

TEST_CASE("no pipe across a gap; a bonded pair conducts whatever its gap", "[heat]") {
  auto e = std::make_unique<Engine>(Comm::world(), heat_settings());
  const double r = 0.6e-3;
  add_ball(*e, 0, Vec3::Zero(), r, 400.0);
  add_ball(*e, 1, Vec3(2 * r + 2e-5, 0, 0), r, 300.0);  // 20 um gap, inside the skin
  e->initialize();
  e->thermal_step(1.0);
  CHECK(temp_of(*e, 0) == 400.0);
  CHECK(temp_of(*e, 1) == 300.0);
  BondParams bp;
  bp.mode = ThetaMode::kRadiusMultiplier;
  bp.theta = 1.0;
  bp.gap = 1e-4;  // bond across the gap
  REQUIRE(e->install_bonds(bp) == 1);
  e->thermal_step(1.0);
  const double G = 1.0 / (kEta * (2 * r + 2e-5));
  CHECK(400.0 - temp_of(*e, 0) == Approx(100.0 * G / (sphere_mass(r, kRho) * kCv)).epsilon(1e-10));
}

TEST_CASE("a 1-D chain between two wall temperatures reaches the linear profile and Q = dT / sum(eta L)", "[heat]") {
  auto e = std::make_unique<Engine>(Comm::world(), heat_settings());
  const std::vector<double> radii = {0.5e-3, 0.8e-3, 0.6e-3, 0.7e-3, 0.55e-3, 0.83e-3, 0.65e-3, 0.5e-3};
  const std::size_t n = radii.size();
  const auto z = chain_positions(radii, radii[0] * (1.0 - 1e-6));
  for (std::size_t k = 0; k < n; ++k) add_ball(*e, static_cast<GlobalId>(k), Vec3(0, 0, z[k]), radii[k], 300.0);
  const double t_hot = 600.0, t_cold = 300.0;
  const double z_top = z[n - 1] + radii[n - 1] * (1.0 - 1e-6);
  e->walls().push_back(Wall::make("bottom", PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()}, 0.0));
  e->walls().push_back(Wall::make("top", PlaneWall{Vec3(0, 0, z_top), -Vec3::UnitZ(), Vec3::Zero()}, 0.0));
  e->walls()[0].temperature = t_hot;
  e->walls()[1].temperature = t_cold;
  e->initialize();
  // Series resistances: wall pipe eta R (L = R_ball), ball pipes eta d.
  std::vector<double> res;
  res.push_back(kEta * radii[0]);
  for (std::size_t k = 1; k < n; ++k) res.push_back(kEta * (z[k] - z[k - 1]));
  res.push_back(kEta * radii[n - 1]);
  double total = 0;
  for (double x : res) total += x;
  const double q = (t_hot - t_cold) / total;
  const double dt = e->thermal_timestep();
  CHECK(dt == Approx(0.8 * e->critical_thermal_timestep()));
  for (int k = 0; k < 200000; ++k) {
    e->thermal_step(dt);
    if (k % 1000 == 999 && std::abs(e->walls()[0].heat_flow + e->walls()[1].heat_flow) < 1e-12 * q) break;
  }
  double t_expect = t_hot;
  for (std::size_t k = 0; k < n; ++k) {
    t_expect -= q * res[k];
    CHECK(temp_of(*e, static_cast<GlobalId>(k)) == Approx(t_expect).epsilon(1e-10));
  }
  CHECK(e->walls()[0].heat_flow == Approx(q).epsilon(1e-9));
  CHECK(e->walls()[1].heat_flow == Approx(-q).epsilon(1e-9));
  CHECK(e->thermal_stats().wall_pipes == 2);
}

TEST_CASE("a network eigenmode decays as the discrete solution (1 - lambda dt)^n", "[heat]") {
  // Uneven radii between two fixed-temperature end balls: C dT/dt = -K (T - T0) with C the
  // heat capacities and K the pipe Laplacian; an eigenvector v of K v = lambda C v evolves
  // under forward Euler as (1 - lambda dt)^n v exactly.
  auto e = std::make_unique<Engine>(Comm::world(), heat_settings());
  const std::vector<double> radii = {0.6e-3,  0.5e-3,  0.8e-3,  0.62e-3, 0.7e-3, 0.55e-3,
                                     0.83e-3, 0.66e-3, 0.51e-3, 0.75e-3, 0.6e-3, 0.7e-3};
  const std::size_t n = radii.size(), m = n - 2;  // interior unknowns 1..n-2
  const auto z = chain_positions(radii, 0.0);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, m), C = Eigen::MatrixXd::Zero(m, m);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double gl = 1.0 / (kEta * (z[k] - z[k - 1])), gr = 1.0 / (kEta * (z[k + 1] - z[k]));
    K(k - 1, k - 1) = gl + gr;
    if (k >= 2) K(k - 1, k - 2) = K(k - 2, k - 1) = -gl;
    C(k - 1, k - 1) = sphere_mass(radii[k], kRho) * kCv;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, C);
  REQUIRE(es.info() == Eigen::Success);
  for (int mode : {0, 3}) {
    const double lambda = es.eigenvalues()(mode);
    Eigen::VectorXd v = es.eigenvectors().col(mode);
    v *= 50.0 / v.cwiseAbs().maxCoeff();
    auto en = std::make_unique<Engine>(Comm::world(), heat_settings());
    const double t0 = 400.0;
    for (std::size_t k = 0; k < n; ++k) {
      const bool end = k == 0 || k + 1 == n;
      add_ball(*en, static_cast<GlobalId>(k), Vec3(0, 0, z[k]), radii[k], end ? t0 : t0 + v(k - 1),
               end ? kFixedTemperature : 0u);
    }
    en->initialize();
    const double dt = en->thermal_timestep();
    const int steps = 300;
    for (int s = 0; s < steps; ++s) en->thermal_step(dt);
    const double amp = std::pow(1.0 - lambda * dt, steps);
    for (std::size_t k = 1; k + 1 < n; ++k)
      CHECK(temp_of(*en, static_cast<GlobalId>(k)) - t0 == Approx(amp * v(k - 1)).margin(1e-9));
    CHECK(temp_of(*en, 0) == t0);
    // And the continuous-time decay exp(-lambda t) to first order in lambda dt.
    if (mode == 0)
      CHECK(amp == Approx(std::exp(-lambda * dt * steps)).epsilon(0.5 * lambda * dt * lambda * dt * steps));
  }
}

TEST_CASE("the explicit thermal step is stable just below its limit and unstable just above", "[heat]") {
  // Two equal balls: the exchange mode has lambda = 2 G / (m c), so forward Euler is stable
  // for dt < 2 / lambda = m c / G: the Gershgorin bound min m c / sum G, tight here.
  const double r = 0.665e-3;
  const double d = 2 * r * (1.0 - 1e-6);
  const double mc = sphere_mass(r, kRho) * kCv;
  const double crit = mc * kEta * d;
  for (double f : {0.98, 1.02}) {
    auto e = std::make_unique<Engine>(Comm::world(), heat_settings());
    add_ball(*e, 0, Vec3::Zero(), r, 310.0);
    add_ball(*e, 1, Vec3(d, 0, 0), r, 290.0);
    e->initialize();
    REQUIRE(e->critical_thermal_timestep() == Approx(crit).epsilon(1e-12));
    for (int k = 0; k < 400; ++k) e->thermal_step(f * crit);
    const double diff = std::abs(temp_of(*e, 0) - temp_of(*e, 1));
    if (f < 1.0) {
      CHECK(diff < 20.0 * 1e-3);  // |1 - 2 f|^400 = 0.96^400 ~ 8e-8
    } else {
      CHECK(diff > 20.0 * 1e3);  // 1.04^400 ~ 6.6e6
    }
    // Either way the heat content is conserved (the instability is a growing oscillation).
    const double q = e->thermal_stats().heat_content;
    CHECK(q == Approx(mc * 600.0).epsilon(1e-9));
  }
}

TEST_CASE("thermal steps leave the mechanics untouched", "[heat]") {
  auto e = std::make_unique<Engine>(Comm::world(), heat_settings());
  const double r = 0.6e-3;
  add_ball(*e, 0, Vec3::Zero(), r, 400.0);
  add_ball(*e, 1, Vec3(2 * r * 0.999, 0, 0), r, 300.0);
  e->initialize();
  e->step();
  const ParticleStore before = e->particles();
  e->thermal_step(0.5);
  const ParticleStore& p = e->particles();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    CHECK(p.x[i] == before.x[i]);
    CHECK(p.f[i] == before.f[i]);
    CHECK(p.r[i] == before.r[i]);
  }
}

TEST_CASE("conduction inside the step (thermal.couple_every) equals separate thermal steps, bit for bit", "[heat]") {
  // The same chain between two wall temperatures, once with Engine::thermal_step(N dt) and
  // once with the conduction fused into the contact loop every N-th mechanical step.
  const std::vector<double> radii = {0.5e-3, 0.8e-3, 0.6e-3, 0.7e-3, 0.55e-3};
  const auto z = chain_positions(radii, radii[0] * (1.0 - 1e-6));
  const double z_top = z.back() + radii.back() * (1.0 - 1e-6);
  auto make = [&](long every) {
    EngineSettings s = heat_settings();
    s.dt = 0.05;  // the balls do not move (kFixedVelocity): any mechanical step will do
    s.thermal.couple_every = every;
    s.thermal.couple_expansion = false;
    auto e = std::make_unique<Engine>(Comm::world(), s);
    for (std::size_t k = 0; k < radii.size(); ++k)
      add_ball(*e, static_cast<GlobalId>(k), Vec3(0, 0, z[k]), radii[k], 300.0 + 10.0 * k);
    e->walls().push_back(Wall::make("bottom", PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()}, 0.0));
    e->walls().push_back(Wall::make("top", PlaneWall{Vec3(0, 0, z_top), -Vec3::UnitZ(), Vec3::Zero()}, 0.0));
    e->walls()[0].temperature = 600.0;
    e->walls()[1].temperature = 300.0;
    e->initialize();
    return e;
  };
  for (long every : {1L, 4L}) {
    auto a = make(0);
    auto b = make(every);
    for (int k = 0; k < 40; ++k) a->thermal_step(every * 0.05);
    b->run(40 * every);
    CHECK(b->thermal_steps() == 40);
    CHECK(b->thermal_time() == Approx(a->thermal_time()).epsilon(1e-14));
    for (std::size_t k = 0; k < radii.size(); ++k)
      CHECK(temp_of(*b, static_cast<GlobalId>(k)) == temp_of(*a, static_cast<GlobalId>(k)));
    CHECK(b->walls()[0].heat_flow == a->walls()[0].heat_flow);
    CHECK(temp_of(*b, 0) != 300.0);
  }
}
