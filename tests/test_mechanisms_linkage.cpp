// type: linkage: the seed four-bar, the slider-crank (both branches, with offset) and the
// quick-return written as general linkages give the dedicated classes' deflections, reactions
// and drive torque over whole runs; branch continuity through a near-toggle region against the
// closed-form four-bar on both branches; topology errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <regex>

#include "MechanismTestKit.hpp"
#include "analyses/Simulation.hpp"
#include "core/Error.hpp"
#include "mechanisms/FourBar.hpp"
#include "mechanisms/Linkage.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;

struct Trace {
  std::vector<Eigen::VectorXd> u;
  std::vector<std::vector<Eigen::Vector2d>> hinge;
  std::vector<double> torque;
  std::vector<std::vector<LinkCoupling>> coupling;
};

Trace run(const Scene& scene) {
  Model model = build_model(scene);
  Trace tr;
  simulate(scene, model, [&](const State& s, const RigidState& r) {
    tr.u.push_back(s.u);
    tr.hinge.push_back(r.hinge_force);
    tr.torque.push_back(r.drive_torque);
    tr.coupling.push_back(r.coupling);
  });
  return tr;
}

// max |a - b| / max |a| per quantity over the whole run.
void expect_same_run(const Trace& a, const Trace& b, double tol, const std::string& what) {
  ASSERT_EQ(a.u.size(), b.u.size()) << what;
  double du = 0, su = 0, dh = 0, sh = 0, dt = 0, st = 0, dp = 0, sp = 0;
  for (std::size_t n = 0; n < a.u.size(); ++n) {
    ASSERT_EQ(a.u[n].size(), b.u[n].size());
    du = std::max(du, (a.u[n] - b.u[n]).cwiseAbs().maxCoeff());
    su = std::max(su, a.u[n].cwiseAbs().maxCoeff());
    ASSERT_EQ(a.hinge[n].size(), b.hinge[n].size());
    for (std::size_t h = 0; h < a.hinge[n].size(); ++h) {
      dh = std::max(dh, (a.hinge[n][h] - b.hinge[n][h]).cwiseAbs().maxCoeff());
      sh = std::max(sh, a.hinge[n][h].cwiseAbs().maxCoeff());
    }
    dt = std::max(dt, std::abs(a.torque[n] - b.torque[n]));
    st = std::max(st, std::abs(a.torque[n]));
    for (std::size_t k = 0; k < a.coupling[n].size(); ++k) {
      const LinkCoupling &x = a.coupling[n][k], &y = b.coupling[n][k];
      dp = std::max({dp, std::abs(x.axial_start - y.axial_start), std::abs(x.start_moment - y.start_moment),
                     std::abs(x.point_force - y.point_force)});
      sp = std::max({sp, std::abs(x.axial_start), std::abs(x.start_moment), std::abs(x.point_force)});
      EXPECT_NEAR(x.point_station, y.point_station, 1e-12) << what << " step " << n << " link " << k;
    }
  }
  ASSERT_GT(su, 0) << what;
  EXPECT_LE(du, tol * su) << what << ": deflection scale " << su << " m";
  EXPECT_LE(dh, tol * sh) << what << ": hinge force scale " << sh << " N";
  EXPECT_LE(dt, tol * st) << what << ": torque scale " << st << " N m";
  EXPECT_LE(dp, tol * sp) << what << ": coupling scale " << sp;
}

TEST(Linkage, SeedFourBarEqualsTheDedicatedClass) {
  for (const char* steps : {"time.steps=30", "time.steps=600"}) {
    const Trace a = run(load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml", {steps}));
    const Trace b = run(load_scene(FLEXLINK_SOURCE_DIR "/input/linkage_vesal_fourbar.yaml", {steps}));
    expect_same_run(a, b, 1e-10, steps);
  }
}

// hermite_fe links: a linkage shares its links' hinge translations exactly as the dedicated four-bar
// does (the same topology, the same DOF numbering), with the crank's root pinned or clamped.
TEST(Linkage, SeedFourBarWithFiniteElementLinksEqualsTheDedicatedClass) {
  for (const char* root : {"model.crank_root=pinned", "model.crank_root=clamped"}) {
    const Scene sa = load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml", {root, "time.steps=600"});
    const Scene sb = load_scene(FLEXLINK_SOURCE_DIR "/input/linkage_vesal_fourbar_fe.yaml", {root, "time.steps=600"});
    {
      const Model ma = build_model(sa), mb = build_model(sb);
      const auto& ea = dynamic_cast<const ElasticModel&>(*ma.system);
      const auto& eb = dynamic_cast<const ElasticModel&>(*mb.system);
      ASSERT_EQ(ea.size(), eb.size()) << root;
      int separate = 0;
      for (int k = 0; k < ea.element_count(); ++k) {
        EXPECT_EQ(ea.dof_map().indices(k), eb.dof_map().indices(k)) << root << " link " << k;
        separate += ea.element(k).dofs();
      }
      // A and B share their translations: 2 global DOFs fewer at each (pinned crank: 1 at A).
      EXPECT_EQ(separate - ea.size(), std::string(root).ends_with("pinned") ? 3 : 4) << root;
      const MechanismTopology ta = ea.mechanism().topology(), tb = eb.mechanism().topology();
      EXPECT_EQ(tb.driven_link, 0);
      EXPECT_EQ(tb.revolute_names, ta.revolute_names);
      ASSERT_EQ(tb.ground.size(), 2u);
      EXPECT_EQ(tb.ground[0].link, 0);
      EXPECT_EQ(tb.ground[0].end, 0);
      EXPECT_EQ(tb.ground[1].link, 2);
      EXPECT_EQ(tb.ground[1].end, 0);
    }
    expect_same_run(run(sa), run(sb), 1e-10, root);
  }
}

// The slider end of a hermite_fe rod: a block on a ground guide slides with the block's mass, as
// the dedicated slider-crank's slider does.
TEST(Linkage, EllenbroekSliderCrankWithFiniteElementLinksEqualsTheDedicatedClass) {
  const Trace a = run(load_scene(FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek_fe.yaml", {"time.steps=540"}));
  const Trace b = run(load_scene(FLEXLINK_SOURCE_DIR "/input/linkage_slider_crank_ellenbroek.yaml",
                                 {"time.steps=540", "model={element: hermite_fe, initial_acceleration: consistent}",
                                  "mechanism.links.rod={points: [A, B], length: 0.3, elements: 8}"}));
  expect_same_run(a, b, 1e-10, "ellenbroek hermite_fe");
}

// A crank listed from its tip (the driven joint at its far point) is refused at its entry: the
// finite-element crank's root is the driven shaft.
TEST(Linkage, FiniteElementLinksNeedTheDrivenJointAtTheCranksRoot) {
  const testkit::TempFile reversed = testkit::write_temp(
      "schema: 1\nmechanism:\n  type: linkage\n  material: {E: 200.0e9, density: 7800}\n"
      "  section: {I: 2.0e-10, area: 5.0265e-5}\n"
      "  points: {O1: [0, 0], O2: [0.7, 0], A: [0.26, 0.15], B: [0.96, 0.54]}\n"
      "  links:\n    crank: {points: [A, O1], length: 0.3, elements: 2}\n"
      "    coupler: {points: [A, B], length: 0.8, elements: 2}\n    rocker: {points: [O2, B], length: 0.6, elements: 2}\n"
      "  joints:\n    O1: {type: revolute, links: [ground, crank]}\n    A: {type: revolute, links: [crank, coupler]}\n"
      "    B: {type: revolute, links: [coupler, rocker]}\n    O2: {type: revolute, links: [ground, rocker]}\n"
      "  driven_joint: O1\n  drive: {theta0_deg: 210, omega0: 0.1, alpha: 0.85}\n"
      "model: {element: hermite_fe}\ntime: {end: 0.1, steps: 10}\n",
      "fe_reversed_crank");
  try {
    build_model(load_scene(reversed.string()));
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(std::regex_search(what, std::regex(R"(fe_reversed_crank[^:]*\.yaml:1[0-9]:\d+)"))) << what;
    EXPECT_NE(what.find("flexible link 'crank'"), std::string::npos) << what;
  }
}

TEST(Linkage, EllenbroekSliderCrankEqualsTheDedicatedClass) {
  const Trace a = run(load_scene(FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml"));
  const Trace b = run(load_scene(FLEXLINK_SOURCE_DIR "/input/linkage_slider_crank_ellenbroek.yaml"));
  expect_same_run(a, b, 1e-10, "ellenbroek");
}

TEST(Linkage, OffsetSliderCrankEqualsTheDedicatedClassOnBothBranches) {
  // Offset 0.04 m, flexible crank and rod, accelerating drive; the slider right or left of the crank.
  for (const int side : {1, -1}) {
    const double r = 0.15, l = 0.3, e = 0.04, th0 = 20 * kPi / 180;
    const Eigen::Vector2d A(r * std::cos(th0), r * std::sin(th0));
    const double bx = A.x() + side * std::sqrt(l * l - (e - A.y()) * (e - A.y()));
    const std::string common =
        "material: {E: 2.0e11, density: 7870}\n  section: {circle: {diameter: 0.006}}\n"
        "  drive: {theta0_deg: 20, omega0: 30, alpha: 40}\n";
    const std::string tail =
        "model: {form: load, initial_acceleration: consistent}\ntime: {end: 0.3, steps: 600}\n"
        "integrator: {type: newmark}\n";
    const testkit::TempFile dedicated = testkit::write_temp(
        "schema: 1\nmechanism:\n  type: slider_crank\n  offset: 0.04\n  branch: " + std::string(side > 0 ? "right" : "left") +
            "\n  " + common + "  links:\n    crank: {length: 0.15, mass_points: 5}\n    rod: {length: 0.3, mass_points: 11}\n"
            "  slider: {mass: 0.05}\n" + tail,
        "sc_dedicated");
    const testkit::TempFile general = testkit::write_temp(
        "schema: 1\nmechanism:\n  type: linkage\n  " + common +
            fmt::format("  points: {{O: [0, 0], A: [{}, {}], B: [{}, 0.05], G1: [-1, 0.04], G2: [1, 0.04]}}\n",
                        A.x(), A.y(), bx + 0.01 * side) +
            "  links:\n    crank: {points: [O, A], length: 0.15, mass_points: 5}\n"
            "    rod: {points: [A, B], length: 0.3, mass_points: 11}\n"
            "  blocks: {slider: {at: B, mass: 0.05}}\n"
            "  joints:\n    O: {type: revolute, links: [ground, crank]}\n    A: {type: revolute, links: [crank, rod]}\n"
            "    B: {type: revolute, links: [rod, slider]}\n"
            "    guide: {type: prismatic, links: [ground, slider], line: [G1, G2]}\n"
            "  driven_joint: O\n" + tail,
        "sc_general");
    const Trace a = run(load_scene(dedicated.string()));
    const Trace b = run(load_scene(general.string()));
    expect_same_run(a, b, 1e-10, side > 0 ? "right" : "left");
  }
}

TEST(Linkage, QuickReturnEqualsTheDedicatedClass) {
  const Trace a = run(load_scene(FLEXLINK_SOURCE_DIR "/input/quick_return_shaper.yaml"));
  const Trace b = run(load_scene(FLEXLINK_SOURCE_DIR "/input/linkage_quick_return_shaper.yaml"));
  expect_same_run(a, b, 1e-10, "quick_return");
  // The block's bearing force is a real load on the rocker.
  double worst = 0;
  for (const auto& c : b.coupling) worst = std::max(worst, std::abs(c[1].point_force));
  EXPECT_GT(worst, 1.0);
}

// A four-bar 0.0002 m from the change point (crank 0.3, coupler 0.8, rocker 0.6, ground 0.5002):
// once a turn the coupler and rocker come within 0.7 deg of folding, where the open and crossed
// assemblies nearly meet. The general solver, stepped 3 deg at a time over three turns, keeps the
// branch it was drawn on: equal to the closed form on that branch.
TEST(Linkage, KeepsItsBranchThroughANearToggle) {
  const double g = 0.5002;
  for (const char* branch : {"open", "crossed"}) {
    const MechanismParts parts = read_four_bar(testkit::yaml_node(fmt::format(
                             "type: four_bar\nground_length: {}\nbranch: {}\nmaterial: {{E: 2.0e11, density: 7800}}\n"
                             "section: {{I: 2.0e-10, area: 5.0e-5}}\nlinks:\n  crank: {{length: 0.3, mass_points: 3}}\n"
                             "  coupler: {{length: 0.8, mass_points: 3}}\n  rocker: {{length: 0.6, mass_points: 3}}\n"
                             "drive: {{theta0_deg: 0}}\n",
                             g, branch)),
                                               "load");
    const auto& closed = dynamic_cast<const FourBar&>(*parts.mechanism);
    const FourBarKinematics k0 = closed.kinematics(0, 0, 0, 0);
    LinkageSpec spec;
    spec.points = {{"O1", {0, 0}}, {"O2", {g, 0}}, {"A", k0.A}, {"B", k0.B + Eigen::Vector2d(0.01, -0.01)}};
    spec.bodies = {{"crank", LinkageBodyKind::link, {"O1", "A"}, 0.3, 1, {0.15, 0}, 0.03, false},
                   {"coupler", LinkageBodyKind::link, {"A", "B"}, 0.8, 1, {0.4, 0}, 0.2, false},
                   {"rocker", LinkageBodyKind::link, {"O2", "B"}, 0.6, 1, {0.3, 0}, 0.12, false}};
    spec.joints = {{"O1", LinkageJointKind::revolute, "ground", "crank", "O1", "", ""},
                   {"A", LinkageJointKind::revolute, "crank", "coupler", "A", "", ""},
                   {"B", LinkageJointKind::revolute, "coupler", "rocker", "B", "", ""},
                   {"O2", LinkageJointKind::revolute, "ground", "rocker", "O2", "", ""}};
    spec.driven_joint = "O1";
    const LinkageKinematics lk(spec, DriveValue{});
    double worst = 0, closest = 1;
    for (int i = 0; i <= 360; ++i) {
      const double th = 3 * kPi / 180 * i;
      const LinkagePose p = lk.pose({.theta = th, .omega = 2.0, .alpha = 0.5}, 0);
      const FourBarKinematics k = closed.kinematics(th, 2.0, 0.5, 0);
      for (int b = 1; b < 3; ++b) {
        worst = std::max(worst, std::abs(std::remainder(p.q[3 * b + 2] - k.theta[b], 2 * kPi)));
        worst = std::max(worst, std::abs(p.qd[3 * b + 2] - k.omega[b]) / 10);
        worst = std::max(worst, std::abs(p.qdd[3 * b + 2] - k.alpha[b]) / 100);
      }
      closest = std::min(closest, std::abs(std::sin(k.theta[2] - k.theta[1])));
    }
    EXPECT_LT(closest, 0.02) << branch;  // the motion does pass the near-toggle
    EXPECT_LE(worst, 1e-9) << branch;
  }
}

TEST(Linkage, RefusesToCrossAToggle) {
  // Exactly at the change point (ground 0.5) the linkage folds flat at crank angle 0 (|A - O2| =
  // coupler - rocker), where the branches meet: started at 30 deg and turned, the solver stops
  // before 360 deg, naming the loop.
  LinkageSpec spec;
  spec.points = {{"O1", {0, 0}}, {"O2", {0.5, 0}}, {"A", {0.26, 0.15}}, {"B", {0.9, 0.55}}};
  spec.bodies = {{"crank", LinkageBodyKind::link, {"O1", "A"}, 0.3, 1, {0.15, 0}, 0.03, false},
                 {"coupler", LinkageBodyKind::link, {"A", "B"}, 0.8, 1, {0.4, 0}, 0.2, false},
                 {"rocker", LinkageBodyKind::link, {"O2", "B"}, 0.6, 1, {0.3, 0}, 0.12, false}};
  spec.joints = {{"O1", LinkageJointKind::revolute, "ground", "crank", "O1", "", ""},
                 {"A", LinkageJointKind::revolute, "crank", "coupler", "A", "", ""},
                 {"B", LinkageJointKind::revolute, "coupler", "rocker", "B", "", ""},
                 {"O2", LinkageJointKind::revolute, "ground", "rocker", "O2", "", ""}};
  spec.driven_joint = "O1";
  const LinkageKinematics lk(spec, DriveValue{.theta = kPi / 6});
  try {
    for (int i = 30; i <= 720; ++i) lk.pose({.theta = kPi / 180 * i, .omega = 1}, 0.01 * i);
    FAIL() << "passed the change point";
  } catch (const KinematicsError& e) {
    const std::string msg = e.what();
    std::smatch m;
    ASSERT_TRUE(std::regex_search(msg, m, std::regex("at crank angle ([0-9.]+) deg"))) << msg;
    const double angle = std::stod(m[1]);
    EXPECT_GT(angle, 330) << msg;
    EXPECT_LE(angle, 360) << msg;
    EXPECT_NE(msg.find("joints O1, A, B, O2"), std::string::npos) << msg;
  }
}

TEST(Linkage, TopologyErrorsNameTheirEntry) {
  auto error_of = [](const std::string& mech) -> std::string {
    const testkit::TempFile f = testkit::write_temp(
        "schema: 1\nmechanism:\n" + mech + "time: {end: 1, steps: 10}\n", "linkage_bad");
    try {
      const Scene scene = load_scene(f.string());
      build_model(scene);
    } catch (const InputError& e) {
      return std::regex_replace(e.what(), std::regex("^.*linkage_bad[^:]*:"), "FILE:");
    }
    return "no error";
  };
  const std::string head =
      "  type: linkage\n  material: {E: 2.0e11, density: 7800}\n  section: {circle: {diameter: 0.01}}\n"
      "  points: {O1: [0, 0], O2: [0.7, 0], A: [0.26, 0.15], B: [0.96, 0.54]}\n"
      "  links:\n    crank: {points: [O1, A], length: 0.3, mass_points: 3}\n"
      "    coupler: {points: [A, B], length: 0.8, mass_points: 3}\n"
      "    rocker: {points: [O2, B], length: 0.6, mass_points: 3}\n"
      "  drive: {theta0_deg: 30}\n";
  const std::string joints =
      "  joints:\n    O1: {type: revolute, links: [ground, crank]}\n    A: {type: revolute, links: [crank, coupler]}\n"
      "    B: {type: revolute, links: [coupler, rocker]}\n";
  EXPECT_EQ(error_of(head + joints + "    O2: {type: revolute, links: [ground, rocker]}\n  driven_joint: O1\n"),
            "no error");
  // Mobility 3: the rocker's ground pivot missing, the rocker hangs from the coupler.
  const std::string e2 = error_of(head + joints + "  driven_joint: O1\n");
  EXPECT_NE(e2.find("mobility 3 (Gruebler: 3 x 3 moving bodies - 2 x 3 joints"), std::string::npos) << e2;
  EXPECT_EQ(e2.rfind("FILE:", 0), 0u) << e2;
  const std::string e3 = error_of(head + joints + "    O2: {type: revolute, links: [ground, rockr]}\n  driven_joint: O1\n");
  EXPECT_NE(e3.find("unknown link or block 'rockr' (did you mean 'rocker'?)"), std::string::npos) << e3;
  const std::string e4 = error_of(head + joints + "    O2: {type: revolute, links: [ground, rocker]}\n  driven_joint: O3\n");
  EXPECT_NE(e4.find("no joint named 'O3'"), std::string::npos) << e4;
}

TEST(Linkage, InfoNamesLoopsAndGrashofClass) {
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/linkage_vesal_fourbar.yaml");
  Model model = build_model(scene);
  const auto& lk = dynamic_cast<const Linkage&>(*model.mechanism);
  const std::string text = lk.topology_text();
  EXPECT_NE(text.find("mobility     1"), std::string::npos) << text;
  EXPECT_NE(text.find("1 independent loop"), std::string::npos) << text;
  // Same class as the dedicated four-bar: crank 0.3, coupler 0.8, rocker 0.6, ground 0.7.
  EXPECT_NE(text.find(grashof_class(0.3, 0.8, 0.6, 0.7)), std::string::npos) << text;
  // A triple-rocker: the crank's range is printed.
  LinkageSpec spec = lk.kinematics().spec();
  spec.points[1].at = {0.95, 0};  // ground 0.95: s + l = 0.3 + 0.95 > 0.8 + 0.6... 1.25 < 1.4, still Grashof
  spec.bodies[2].length = 0.3;    // rocker 0.3: 0.3 + 0.95 = 1.25 > 0.8 + 0.3 = 1.1, non-Grashof
  spec.points[3].at = {1.0, 0.29};
  const LinkageKinematics tr(spec, DriveValue{.theta = 30 * kPi / 180});
  const std::string t2 = tr.topology_text();
  EXPECT_NE(t2.find("triple-rocker, the crank cannot turn fully"), std::string::npos) << t2;
}

}  // namespace
}  // namespace flexlink
