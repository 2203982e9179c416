// The seed's figure statements (figures 8-19) checked on the seed scene at a fine step
// (30 000 steps, dt = 1e-4 s). The scene is undamped: the elastic vibration excited at t = 0 keeps
// ringing on top of the quasi-static deflection K(t)^-1 F(t), so statements about signs and
// orderings at every instant hold for the quasi-static part (the seed's curves), while the dynamic
// deflection crosses zero wherever the vibration does (crank point 1: 146 sign changes in 3 s).
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <cmath>

#include "TestSupport.hpp"

namespace flexlink {
namespace {

constexpr int kCrank = 0, kCoupler = 5, kRocker = 18;  // DOF offsets of the seed scene

struct SeedRun {
  test::Trajectory dynamic, quasi_static;
  std::vector<double> coupler_load;  // F at coupler point 7 (d'Alembert load direction)
};

SeedRun seed_run(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> o{"time.steps=30000"};
  o.insert(o.end(), extra.begin(), extra.end());
  const Scene scene = load_scene(test::seed_scene_path(), o);
  Model model = build_model(scene);
  SeedRun r;
  SparseMatrix K = model.system->pattern();
  Eigen::SparseLU<SparseMatrix> lu;
  lu.analyzePattern(K);
  Vector F;
  simulate(scene, model, [&](const State& s, const RigidState&) {
    r.dynamic.t.push_back(s.t);
    r.dynamic.u.push_back(s.u);
    model.system->assemble(0, 0, 1, K);
    model.system->load(F);
    lu.factorize(K);
    r.quasi_static.u.push_back(lu.solve(F));
    r.coupler_load.push_back(F[kCoupler + 6]);
  });
  return r;
}

const SeedRun& seed() {
  static const SeedRun run = seed_run();
  return run;
}

double max_abs(const test::Trajectory& t, int offset, int n) {
  double m = 0;
  for (const auto& u : t.u) m = std::max(m, u.segment(offset, n).cwiseAbs().maxCoeff());
  return m;
}

int argmax_point(const test::Trajectory& t, int offset, int n) {
  double m = 0;
  int at = 0;
  for (const auto& u : t.u)
    for (int j = 0; j < n; ++j)
      if (std::abs(u[offset + j]) > m) m = std::abs(u[offset + j]), at = j + 1;
  return at;
}

TEST(SeedStatements, DeflectionIsLargestMidLink) {
  EXPECT_EQ(argmax_point(seed().dynamic, kCrank, 5), 3);
  EXPECT_EQ(argmax_point(seed().dynamic, kCoupler, 13), 7);
  const int rocker = argmax_point(seed().dynamic, kRocker, 10);
  EXPECT_TRUE(rocker == 5 || rocker == 6) << rocker;
}

// Figures 8-10: crank point 3 > point 1, coupler point 9 > point 2, rocker point 6 > point 2, at
// every instant of the quasi-static deflection except within 2 % of the larger point's peak of a
// common zero crossing; for the dynamic deflection in the RMS over the motion.
TEST(SeedStatements, MidPointsDeflectMoreThanPointsNearTheHinges) {
  struct Pair {
    int larger, smaller;
  };
  for (const Pair p : {Pair{kCrank + 2, kCrank + 0}, Pair{kCoupler + 8, kCoupler + 1}, Pair{kRocker + 5, kRocker + 1}}) {
    double peak = 0, rms_l = 0, rms_s = 0;
    for (const auto& u : seed().quasi_static.u) peak = std::max(peak, std::abs(u[p.larger]));
    for (const auto& u : seed().quasi_static.u)
      if (std::abs(u[p.larger]) > 0.02 * peak) EXPECT_GT(std::abs(u[p.larger]), std::abs(u[p.smaller]));
    for (const auto& u : seed().dynamic.u) rms_l += u[p.larger] * u[p.larger], rms_s += u[p.smaller] * u[p.smaller];
    EXPECT_GT(rms_l, rms_s) << "DOF " << p.larger << " vs " << p.smaller;
  }
}

// Figure 9: the coupler starts deflecting opposite to its motion, i.e. along its d'Alembert load.
TEST(SeedStatements, CouplerStartsOppositeToItsMotion) {
  for (std::size_t n = 1; n <= 300; ++n)  // first 30 ms
    EXPECT_GT(seed().dynamic.u[n][kCoupler + 6] * seed().coupler_load[n], 0.0) << "step " << n;
}

// Figure 13: crank point 1 changes sign twice in 3 s.
TEST(SeedStatements, CrankPointOneChangesSignTwice) {
  int changes = 0;
  const auto& q = seed().quasi_static.u;
  for (std::size_t n = 2; n < q.size(); ++n) changes += q[n][kCrank] * q[n - 1][kCrank] < 0;
  EXPECT_EQ(changes, 2);
}

// Figures 16-17: a higher E or I lowers the deflection of every link (linear model: halves it).
TEST(SeedStatements, StifferLinksDeflectLess) {
  for (const char* change : {"mechanism.material.E=400e9", "mechanism.section.I=4e-10"}) {
    const SeedRun stiffer = seed_run({change});
    for (auto [offset, n] : {std::pair{kCrank, 5}, {kCoupler, 13}, {kRocker, 10}}) {
      const double ratio = max_abs(stiffer.dynamic, offset, n) / max_abs(seed().dynamic, offset, n);
      EXPECT_LT(ratio, 0.51) << change;
      EXPECT_GT(ratio, 0.49) << change;
    }
  }
}

// Figures 11-12, 15, 18-19: results agree for different mass and time divisions, and agree better
// as the divisions are refined. Mass: the coupler's peak with 13 and 27 points agrees within 1 %
// (measured 0.8 %). Time: the pointwise difference between 30 000 and 60 000 steps (6.3 %; the
// undamped high modes accumulate phase error) shrinks at 60 000 vs 120 000 steps (2.6 %).
TEST(SeedStatements, DivisionsAgreeAndConverge) {
  const SeedRun finer_mass = seed_run({"mechanism.links.coupler.mass_points=27"});
  EXPECT_NEAR(max_abs(finer_mass.dynamic, kCoupler, 27) / max_abs(seed().dynamic, kCoupler, 13), 1.0, 0.01);
  const SeedRun fine = seed_run({"time.steps=60000"}), finer = seed_run({"time.steps=120000"});
  auto difference = [](const test::Trajectory& coarse, const test::Trajectory& fine) {
    const std::size_t ratio = (fine.u.size() - 1) / (coarse.u.size() - 1);
    double diff = 0, scale = 0;
    for (std::size_t n = 0; n < coarse.u.size(); ++n) {
      diff = std::max(diff, (coarse.u[n] - fine.u[n * ratio]).cwiseAbs().maxCoeff());
      scale = std::max(scale, fine.u[n * ratio].cwiseAbs().maxCoeff());
    }
    return diff / scale;
  };
  const double d1 = difference(seed().dynamic, fine.dynamic), d2 = difference(fine.dynamic, finer.dynamic);
  EXPECT_LT(d2, 0.5 * d1) << d1 << " " << d2;
}

}  // namespace
}  // namespace flexlink
