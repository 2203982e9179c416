// The output mapping beyond deflection and moment, for hermite_fe and lumped_fd: slope, axial force,
// axial stress and the combined extreme-fibre stresses against cases with known answers (a spinning
// link in pure tension, a pinned beam under a uniform load), and the run's files slope.csv,
// axial.csv, axial_stress.csv, stress_max.csv, stress_min.csv and hinges.csv.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "TestSupport.hpp"
#include "core/Error.hpp"
#include "elements/HermiteFeLink.hpp"
#include "elements/LumpedFdLink.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {
namespace {

namespace fs = std::filesystem;

// 8 x 8 mm steel bar.
LinkSpec bar(double L, int elements, int mass_points) {
  LinkSpec s;
  const double b = 0.008;
  s.name = "bar";
  s.length = L;
  s.E = 2e11;
  s.area = b * b;
  s.I = b * b * b * b / 12;
  s.mass = 7870 * s.area * L;
  s.fibre_distance = b / 2;
  s.elements = elements;
  s.mass_points = mass_points;
  return s;
}

// The static solution K q = F of an element at its last update() (dense, its own DOFs).
Eigen::VectorXd static_solution(const LinkElement& e) {
  std::vector<double> v(e.pattern().size());
  e.values(0, 0, 1, v.data());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(e.dofs(), e.dofs());
  for (std::size_t k = 0; k < v.size(); ++k) K(e.pattern()[k].first, e.pattern()[k].second) += v[k];
  Eigen::VectorXd f(e.dofs());
  e.load(f);
  return K.partialPivLu().solve(f);
}

// A link spinning at constant Omega about its start hinge, the far end free along the chord: the
// centrifugal load rho A Omega^2 x stretches it, N(x) = rho A Omega^2 (L^2 - x^2) / 2 >= 0 (pure
// tension, zero at the free end). The FE nodal displacements of linear bar elements are exact, so
// EA u' on element e is the element's mean of N; the output at a node is the mean of its elements'.
TEST(HermiteFeOutput, SpinningLinkIsInPureTension) {
  const double L = 0.5, Omega = 40;
  for (int k : {2, 5}) {
    HermiteFeLink e(bar(L, k, 0));
    HermiteFeEnd start, end;
    end.translation = HermiteFeEnd::Translation::slide;  // along the chord (guide angle = theta = 0)
    e.set_ends(start, end);
    e.set_geometric_stiffness(false);  // K = K_e: the centrifugal load alone, no softening
    LinkMotion m;
    m.omega = Omega;
    e.update(m, {});
    StationOutput out;
    e.output(static_solution(e), kAxialForce | kAxialStress | kCombinedStress | kStress | kMoment, out);
    const double rhoA = e.mass() / L, h = L / k;
    auto element_mean = [&](int i) {  // mean of N over element i
      const double a = i * h;
      return rhoA * Omega * Omega / 2 * (L * L - (a * a + a * h + h * h / 3));
    };
    const double area = 0.008 * 0.008;
    for (int n = 0; n <= k; ++n) {
      const double want = n == 0 ? element_mean(0) : n == k ? element_mean(k - 1) : (element_mean(n - 1) + element_mean(n)) / 2;
      EXPECT_NEAR(out.axial_force[n], want, 1e-9 * element_mean(0)) << "k " << k << " node " << n;
      EXPECT_GT(out.axial_force[n], 0) << "tension is positive";
      EXPECT_GT(out.axial_stress[n], 0) << "N/A > 0 in tension";
      EXPECT_DOUBLE_EQ(out.axial_stress[n], out.axial_force[n] / area);
      // No transverse load: no bending, both extreme fibres carry N/A.
      EXPECT_NEAR(out.moment[n], 0, 1e-12);
      EXPECT_NEAR(out.stress_max[n], out.axial_stress[n], 1e-6 * out.axial_stress[0]);
      EXPECT_NEAR(out.stress_min[n], out.axial_stress[n], 1e-6 * out.axial_stress[0]);
    }
    // The root's exact value rho A Omega^2 L^2 / 2 within the first element's O(h^2) averaging.
    EXPECT_NEAR(out.axial_force[0], rhoA * Omega * Omega * L * L / 2, rhoA * Omega * Omega * h * h);
  }
}

// lumped_fd's axial force is the rigid motion's tension at the mass points: the same spinning link,
// and a link pulled at its start (Q_O = -P, the hinge pulling it backwards: tension P).
TEST(HermiteFeOutput, LumpedFdAxialForceIsTheRigidTension) {
  const double L = 0.5, Omega = 40;
  const int n = 10;
  LumpedFdLink e(bar(L, 0, n));
  ASSERT_TRUE(e.output_fields() & kAxialForce);
  ASSERT_TRUE(e.output_fields() & kCombinedStress);
  // Spinning, the hinge at the start holds the whole centrifugal force: Q_O = -m Omega^2 L / 2.
  LinkMotion m;
  m.omega = Omega;
  LinkCoupling c;
  c.axial_start = -e.mass() * Omega * Omega * L / 2;
  e.update(m, c);
  StationOutput out;
  e.output(Eigen::VectorXd::Zero(n), kAxialForce | kAxialStress, out);
  const double mj = e.mass() / n;
  for (int p = 0; p < n; ++p) {
    // Left of point p: Q_O plus the points before it; the point's own share half on each side.
    double left = -c.axial_start;
    for (int j = 0; j < p; ++j) left -= mj * Omega * Omega * e.stations()[j];
    const double want = left - 0.5 * mj * Omega * Omega * e.stations()[p];
    EXPECT_NEAR(out.axial_force[p], want, 1e-12 * std::abs(c.axial_start)) << p;
    EXPECT_GT(out.axial_stress[p], 0);
  }
  // At rest, pulled at its start: uniform tension P.
  c.axial_start = -120;
  e.update(LinkMotion{}, c);
  e.output(Eigen::VectorXd::Zero(n), kAxialForce | kAxialStress, out);
  for (int p = 0; p < n; ++p) {
    EXPECT_DOUBLE_EQ(out.axial_force[p], 120);
    EXPECT_DOUBLE_EQ(out.axial_stress[p], 120 / (0.008 * 0.008));
  }
  // Without the section's area there is no axial stress (the force stays).
  LinkSpec no_area = bar(L, 0, n);
  no_area.area = 0;
  const LumpedFdLink f(no_area);
  EXPECT_TRUE(f.output_fields() & kAxialForce);
  EXPECT_FALSE(f.output_fields() & (kAxialStress | kCombinedStress));
}

// Pinned-pinned beam under a uniform transverse load q (rigid acceleration -q / rho A along e_y):
// v'(x) = q (L^3 - 6 L x^2 + 4 x^3) / (24 EI), M(x) = q x (L - x) / 2 (sagging positive). hermite_fe's
// nodal rotations are exact; lumped_fd's three-point slope converges at second order.
TEST(HermiteFeOutput, SlopeUnderAUniformLoad) {
  const double L = 0.6;
  const LinkSpec spec = bar(L, 6, 0);
  const double EI = spec.E * spec.I, rhoA = spec.mass / L, g = 50;
  const double q = rhoA * g;
  auto exact_slope = [&](double x) { return q * (L * L * L - 6 * L * x * x + 4 * x * x * x) / (24 * EI); };
  LinkMotion m;
  m.origin_acc = Eigen::Vector2d(0, -g);  // p_y = -rho A (R''.e_y) = +q
  {
    HermiteFeLink e(spec);  // default ends: translations held, rotations free
    e.set_geometric_stiffness(false);
    e.update(m, {});
    StationOutput out;
    e.output(static_solution(e), kSlope | kMoment | kStress | kCombinedStress | kAxialForce, out);
    for (int i = 0; i < e.station_count(); ++i) {
      const double x = e.stations()[i];
      EXPECT_NEAR(out.slope[i], exact_slope(x), 1e-9 * exact_slope(0)) << "node " << i;
      // Combined stresses: the axial force is zero here (held ends, no axial load): +-|M| c / I.
      EXPECT_NEAR(out.stress_max[i], std::abs(out.stress[i]) + out.axial_force[i] / spec.area, 1e-6);
      EXPECT_NEAR(out.stress_min[i], -std::abs(out.stress[i]) + out.axial_force[i] / spec.area, 1e-6);
    }
    EXPECT_GT(out.slope[0], 0);  // the load lifts the beam: rising at the start
    EXPECT_LT(out.slope[e.station_count() - 1], 0);
  }
  double previous = 0;
  for (int n : {10, 20, 40}) {
    LumpedFdLink e(bar(L, 0, n));
    e.set_geometric_stiffness(false);
    e.update(m, {});
    StationOutput out;
    e.output(static_solution(e), kSlope, out);
    double err = 0;
    for (int p = 0; p < n; ++p) err = std::max(err, std::abs(out.slope[p] - exact_slope(e.stations()[p])));
    err /= exact_slope(0);
    if (previous > 0) {
      const double order = std::log2(previous / err);
      EXPECT_GT(order, 1.8) << "N " << n << " error " << err;
      EXPECT_LT(order, 2.2) << "N " << n << " error " << err;
    }
    previous = err;
  }
  EXPECT_LT(previous, 2e-3);
}

// A block held by its other member slides in the link's slot: a transverse support moving with the
// block's station. Pinned-pinned beam under a uniform load q with the support at a: its reaction is
// R = q L (L^3 - 2 L a^2 + a^3) / (8 a (L - a)^2) (compatibility of the two simple-beam deflections
// at a; 5 q L / 8 at mid-span), the beam pushed back against the load. At a node the FE solution is
// exact (to the penalty's 1e-6); between nodes the support sees the element's cubic, and the
// reaction reaches the penalty's level once the elements are refined.
TEST(HermiteFeOutput, SlotSupportCarriesTheKnownReaction) {
  const double L = 0.6, g = 50;
  LinkMotion m;
  m.origin_acc = Eigen::Vector2d(0, -g);  // p_y = +q
  auto reaction = [&](int k, double a) {
    HermiteFeLink e(bar(L, k, 0));
    e.set_slot_support(true);
    e.set_geometric_stiffness(false);
    LinkCoupling c;
    c.point_station = a;
    c.point_force = 1e3;  // the block's rigid bearing force: replaced by the support's reaction
    e.update(m, c);
    const Eigen::VectorXd q = static_solution(e);
    StationOutput out;
    e.output(q, kDeflection, out);
    return std::pair{e.slot_force(q), out.deflection};
  };
  const double q = bar(L, 1, 0).mass / L * g;
  auto exact = [&](double a) { return q * L * (L * L * L - 2 * L * a * a + a * a * a) / (8 * a * (L - a) * (L - a)); };
  {
    const auto [force, v] = reaction(8, L / 2);
    EXPECT_NEAR(-force, 5 * q * L / 8, 1e-5 * q * L) << "mid-span: 5 q L / 8";
    EXPECT_LT(force, 0) << "the support pushes against the upward load";
    // The spring gives way by R / k: R L^3 / (1e6 48 EI) = 4e-5 of the two-span beam's largest v.
    EXPECT_NEAR(v[4], 0, 1e-4 * v.cwiseAbs().maxCoeff());
    const double x = 0.75 * L, R = 5 * q * L / 8;  // two-span beam: v(3L/4) from superposition
    const double vq = q * x * (L * L * L - 2 * L * x * x + x * x * x) / (24 * 2e11 * bar(L, 1, 0).I);
    const double vp = -R * (L / 2) * (L - x) * (L * L - (L / 2) * (L / 2) - (L - x) * (L - x)) / (6 * 2e11 * bar(L, 1, 0).I * L);
    EXPECT_NEAR(v[6], vq + vp, 1e-5 * std::abs(vq));
  }
  // Between nodes (a = 0.37 L): 0.4 % off at 4 elements, then at the penalty's own level (the
  // spring's compliance, about 1 / kSupportFactor of the reaction) from 8 elements on.
  const double a = 0.37 * L;
  EXPECT_LT(std::abs(-reaction(4, a).first - exact(a)) / exact(a), 1e-2);
  for (int k : {8, 16}) EXPECT_LT(std::abs(-reaction(k, a).first - exact(a)) / exact(a), 2e-6) << k;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<double> numbers_of(const std::string& line) {
  std::vector<double> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(std::stod(cell));
  return out;
}

// The hermite_fe four-bar's files: one column per node for every field, the combined stresses
// N/A +- |M| c/I from the run's own axial and stress files, and hinges.csv holding the shared
// translations of A and B (the crank's tip moves along the crank: crank_root pinned).
TEST(HermiteFeOutput, FourBarFilesHoldEveryField) {
  const fs::path dir = fs::temp_directory_path() / "flexlink_tests" / "fe_output_fields";
  fs::remove_all(dir);
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml",
                                 {"time.steps=300", "output.fields=[deflection, stress, slope, axial, axial_stress, "
                                                    "combined, hinges]"});
  run_scene(scene, dir);
  std::string expected = "t";
  for (auto [name, n] : {std::pair{"crank", 5}, {"coupler", 9}, {"rocker", 7}})
    for (int j = 1; j <= n; ++j) expected += "," + std::string(name) + "." + std::to_string(j);
  std::map<std::string, std::vector<std::string>> files;
  for (const char* f : {"deflection.csv", "stress.csv", "slope.csv", "axial.csv", "axial_stress.csv", "stress_max.csv",
                        "stress_min.csv"}) {
    files[f] = lines_of(dir / f);
    ASSERT_EQ(files[f].size(), 302u) << f;
    EXPECT_EQ(files[f][0], expected) << f;
  }
  EXPECT_FALSE(fs::exists(dir / "moment.csv"));
  const auto hinges = lines_of(dir / "hinges.csv");
  ASSERT_EQ(hinges.size(), 302u);
  EXPECT_EQ(hinges[0], "t,A.x,A.y,B.x,B.y");
  const double area = 5.0265e-5;
  double largest_axial = 0, largest_hinge = 0;
  for (std::size_t r = 1; r < 302; ++r) {
    const auto s = numbers_of(files["stress.csv"][r]), a = numbers_of(files["axial.csv"][r]);
    const auto as = numbers_of(files["axial_stress.csv"][r]);
    const auto mx = numbers_of(files["stress_max.csv"][r]), mn = numbers_of(files["stress_min.csv"][r]);
    for (std::size_t c = 1; c < s.size(); ++c) {
      EXPECT_NEAR(as[c], a[c] / area, 1e-9 * std::abs(as[c]) + 1e-9);
      EXPECT_NEAR(mx[c], as[c] + std::abs(s[c]), 1e-9 * (std::abs(mx[c]) + 1));
      EXPECT_NEAR(mn[c], as[c] - std::abs(s[c]), 1e-9 * (std::abs(mn[c]) + 1));
      largest_axial = std::max(largest_axial, std::abs(a[c]));
    }
    const auto h = numbers_of(hinges[r]);
    // A on the crank's chord: cross(e1, dA) = 0 with theta1 = 30 deg + 0.1 t + 0.85 t^2 / 2.
    const double t = h[0], th = 30 * std::numbers::pi / 180 + 0.1 * t + 0.85 * t * t / 2;
    EXPECT_NEAR(std::cos(th) * h[2] - std::sin(th) * h[1], 0, 1e-12 * (std::abs(h[1]) + std::abs(h[2])) + 1e-18);
    largest_hinge = std::max({largest_hinge, std::abs(h[1]), std::abs(h[3]), std::abs(h[4])});
  }
  EXPECT_GT(largest_axial, 0.01);  // the links carry axial force: the columns are not empty zeros
  EXPECT_GT(largest_hinge, 1e-9);
}

// hinges.csv: the value written for a joint is the joint's shared DOFs, seen from both links.
TEST(HermiteFeOutput, HingeDisplacementIsTheSameFromBothLinks) {
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml",
                                 {"time.steps=50", "model.crank_root=clamped"});
  Model model = build_model(scene);
  const auto& em = dynamic_cast<const ElasticModel&>(*model.system);
  const MechanismTopology top = em.mechanism().topology();
  double largest = 0;
  simulate(scene, model, [&](const State& s, const RigidState&) {
    for (const auto& [a, b] : top.revolute) {
      Eigen::VectorXd la, lb;
      em.local_values(a.link, s.u, la);
      em.local_values(b.link, s.u, lb);
      Eigen::Vector2d da, db;
      ASSERT_TRUE(em.element(a.link).hinge_displacement(la, a.end, da));
      ASSERT_TRUE(em.element(b.link).hinge_displacement(lb, b.end, db));
      EXPECT_EQ(da, db);
      largest = std::max(largest, da.norm());
    }
    for (const LinkEnd& g : top.ground) {  // ground pivots are held
      Eigen::VectorXd l;
      em.local_values(g.link, s.u, l);
      Eigen::Vector2d d;
      EXPECT_FALSE(em.element(g.link).hinge_displacement(l, g.end, d));
    }
  });
  EXPECT_GT(largest, 1e-9);
}

// Asking for a field no link gives is an error at output.fields, file:line:col.
TEST(HermiteFeOutput, HingesOfALumpedSceneAreAnErrorAtTheField) {
  std::ifstream in(test::seed_scene_path());
  std::stringstream text;
  text << in.rdbuf();
  std::string scene_text = text.str();
  const std::string line = "output: {fields: [deflection, moment, stress, reactions], every: 1}";
  const auto at = scene_text.find(line);
  ASSERT_NE(at, std::string::npos);
  scene_text.replace(at, line.size(), "output: {fields: [deflection, hinges], every: 1}");
  const std::string file = test::write_scene(scene_text);
  try {
    run_scene(load_scene(file), fs::temp_directory_path() / "flexlink_tests" / "fe_output_no_hinges");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fs::path(file).filename().string() + ":"), std::string::npos) << what;
    EXPECT_NE(what.find("no hinge of this model moves elastically"), std::string::npos) << what;
  }
  // The seed's section has no area: no axial stress.
  const Scene no_area = load_scene(test::seed_scene_path(), {"output.fields=[axial_stress]"});
  EXPECT_THROW(run_scene(no_area, fs::temp_directory_path() / "flexlink_tests" / "fe_output_no_area"), InputError);
}

}  // namespace
}  // namespace flexlink
