// Rigid links: no DOFs, their mass still in the reactions; the whole pipeline (elastic system,
// recorder, summary) copes with 0-DOF links; the inertia resultant is the sum over the masses.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "MechanismTestKit.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "elements/LumpedFdLink.hpp"
#include "elements/RigidLink.hpp"
#include "mechanisms/FourBar.hpp"

namespace flexlink {
namespace {

std::string four_bar(const std::string& crank) {
  return "type: four_bar\nground_length: 0.7\nmaterial: {E: 200.0e9, density: 7800}\n"
         "section: {I: 2.0e-10, fibre_distance: 0.004}\nlinks:\n  crank: " + crank +
         "\n  coupler: {length: 0.8, mass: 0.314, mass_points: 13}\n"
         "  rocker: {length: 0.6, mass: 0.235, mass_points: 10}\n"
         "drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}\n";
}

std::string scene(const std::string& mechanism, const std::string& rest) {
  std::string indented;
  std::istringstream in(mechanism);
  for (std::string line; std::getline(in, line);) indented += "  " + line + "\n";
  return "schema: 1\nmechanism:\n" + indented + rest;
}

TEST(RigidLink, HasNoDofsAndTheMomentsOfAUniformRod) {
  const SceneNode m = testkit::yaml_node("links: {crank: {length: 0.3, mass: 0.118, rigid: true}}");
  const LinkSpec spec = parse_link(m, "crank");
  EXPECT_TRUE(spec.rigid);
  const RigidLink r(spec);
  EXPECT_EQ(r.dofs(), 0);
  EXPECT_EQ(r.mass(), 0.118);
  EXPECT_DOUBLE_EQ(r.first_moment(), 0.118 * 0.3 / 2);
  EXPECT_DOUBLE_EQ(r.second_moment(), 0.118 * 0.09 / 3);
  EXPECT_TRUE(r.pattern().empty());
  EXPECT_EQ(r.stations().size(), 0);
  EXPECT_EQ(r.stress_per_moment(), 0.0);
  // Mass from density and section, without E being used.
  const SceneNode d = testkit::yaml_node(
      "material: {E: 1.0, density: 7870}\nsection: {circle: {diameter: 0.006}}\nlinks: {crank: {length: 0.15, rigid: true}}");
  EXPECT_NEAR(parse_link(d, "crank").mass, 7870 * std::numbers::pi * 9e-6 * 0.15, 1e-15);
  // A rigid link's own material needs no E (nothing bends).
  const SceneNode own = testkit::yaml_node(
      "links: {crank: {length: 0.15, rigid: true, material: {density: 7870}, section: {circle: {diameter: 0.006}}}}");
  EXPECT_NEAR(parse_link(own, "crank").mass, 7870 * std::numbers::pi * 9e-6 * 0.15, 1e-15);
}

TEST(RigidLink, MassPointsOnARigidLinkAreAnError) {
  const SceneNode m = testkit::yaml_node("links: {crank: {length: 0.3, mass: 0.1, rigid: true, mass_points: 5}}");
  EXPECT_THROW(parse_link(m, "crank"), InputError);
}

TEST(RigidLink, InertiaResultantIsTheSumOverTheMasses) {
  // Lumped link: compare with sum_j -m_j a_j over the stations; rigid link: with the integral of
  // a uniform rod, done as a fine midpoint sum.
  const SceneNode m = testkit::yaml_node(
      "material: {E: 2e11}\nsection: {I: 1e-10}\nlinks: {a: {length: 0.4, mass: 0.2, mass_points: 7}, "
      "b: {length: 0.4, mass: 0.2, rigid: true}}");
  const LinkMotion motion{0.7, 3.0, -5.0, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(4.0, -2.0)};
  const Eigen::Vector2d ex = testkit::unit(motion.theta), ey(-ex.y(), ex.x());
  auto sum = [&](int n, double mj, auto station) {
    Eigen::Vector2d f = Eigen::Vector2d::Zero();
    double mo = 0;
    for (int j = 0; j < n; ++j) {
      const double x = station(j);
      const Eigen::Vector2d a = motion.origin_acc + x * (motion.alpha * ey - motion.omega * motion.omega * ex);
      f -= mj * a;
      mo += testkit::cross(x * ex, -mj * a);
    }
    return InertiaResultant{f, mo};
  };
  const LumpedFdLink lumped(parse_link(m, "a"));
  const InertiaResultant dl = inertia_resultant(link_inertia(lumped), motion);
  const InertiaResultant sl = sum(7, 0.2 / 7, [&](int j) { return lumped.stations()[j]; });
  EXPECT_LE((dl.force - sl.force).norm(), 1e-13);
  EXPECT_NEAR(dl.moment_about_start, sl.moment_about_start, 1e-13);
  const RigidLink rigid(parse_link(m, "b"));
  const int n = 200000;
  const InertiaResultant dr = inertia_resultant(link_inertia(rigid), motion);
  const InertiaResultant sr = sum(n, 0.2 / n, [&](int j) { return 0.4 * (j + 0.5) / n; });
  EXPECT_LE((dr.force - sr.force).norm(), 1e-9);
  EXPECT_NEAR(dr.moment_about_start, sr.moment_about_start, 1e-9);  // midpoint rule error ~ 1/n^2
}

TEST(RigidLink, RigidCrankLeavesCouplerAndRockerUnchangedAndShiftsTheTorqueByItsInertia) {
  // With rigid-reaction coupling the coupler and rocker see the crank only through the motion of
  // A, so their deflections do not change when the crank becomes rigid; the drive torque changes
  // by (S2_rigid - S2_lumped) alpha1, the crank's own inertia about O1.
  const std::string rest = "time: {end: 3.0, steps: 300}\noutput: {fields: [deflection]}\n";
  const Scene flexible = load_scene(testkit::write_temp(scene(four_bar("{length: 0.3, mass: 0.118, mass_points: 5}"), rest), "fb").string());
  const Scene rigid = load_scene(testkit::write_temp(scene(four_bar("{length: 0.3, mass: 0.118, rigid: true}"), rest), "fb").string());
  Model mf = build_model(flexible), mr = build_model(rigid);
  EXPECT_EQ(mf.system->size(), 28);
  EXPECT_EQ(mr.system->size(), 23);
  std::vector<Vector> uf, ur;
  std::vector<double> tf, tr;
  simulate(flexible, mf, [&](const State& s, const RigidState& r) { uf.push_back(s.u.tail(23)); tf.push_back(r.drive_torque); });
  simulate(rigid, mr, [&](const State& s, const RigidState& r) { ur.push_back(s.u); tr.push_back(r.drive_torque); });
  ASSERT_EQ(uf.size(), ur.size());
  const double m = 0.118, L = 0.3, n = 5;
  const double dS2 = m * L * L / 3 - m * L * L * (4 * n * n - 1) / (12 * n * n);
  double worst_u = 0, scale = 0;
  for (std::size_t i = 0; i < uf.size(); ++i) {
    worst_u = std::max(worst_u, (uf[i] - ur[i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, uf[i].cwiseAbs().maxCoeff());
    EXPECT_NEAR(tr[i] - tf[i], dS2 * 0.85, 1e-12 * std::abs(tf[i]) + 1e-15) << i;
  }
  EXPECT_GT(scale, 1e-6);
  EXPECT_LE(worst_u, 1e-12 * scale);
}

TEST(RigidLink, OutputsHaveNoColumnsForARigidLink) {
  const auto file = testkit::write_temp(
      scene(four_bar("{length: 0.3, mass: 0.118, rigid: true}"),
            "time: {end: 0.5, steps: 5}\noutput: {fields: [deflection, moment, stress, reactions]}\n"),
      "fb_rigid");
  const auto dir = std::filesystem::temp_directory_path() / (file.stem().string() + "_out");
  run_scene(load_scene(file.string()), dir);
  for (const char* f : {"deflection.csv", "moment.csv", "stress.csv"}) {
    std::ifstream in(dir / f);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header.find("crank"), std::string::npos) << f << ": " << header;
    EXPECT_EQ(header.rfind("t,coupler.1,", 0), 0u) << f << ": " << header;
    int rows = 0;
    for (std::string line; std::getline(in, line);) ++rows;
    EXPECT_EQ(rows, 6) << f;
  }
  std::ifstream in(dir / "summary.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"crank\": {\"rigid\": true}"), std::string::npos) << json;
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  std::filesystem::remove_all(dir);
}

TEST(RigidLink, AllLinksRigidIsAnInputError) {
  const std::string all_rigid =
      "type: four_bar\nground_length: 0.7\nlinks:\n  crank: {length: 0.3, mass: 0.1, rigid: true}\n"
      "  coupler: {length: 0.8, mass: 0.3, rigid: true}\n  rocker: {length: 0.6, mass: 0.2, rigid: true}\n"
      "drive: {omega0: 1}\n";
  const Scene s = load_scene(testkit::write_temp(scene(all_rigid, "time: {end: 1, steps: 10}\noutput: {fields: [deflection]}\n"), "rigid").string());
  EXPECT_THROW(build_model(s), InputError);
}

}  // namespace
}  // namespace flexlink
