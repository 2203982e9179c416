// The fatigue analysis (analyses/Fatigue): the fibre stresses' sign on a known case, the material
// keys, the damage per revolution against an independent count of the steady stress CSV files, the
// Basquin scaling of the life with speed, and a speed without a life.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "TestSupport.hpp"
#include "analyses/Fatigue.hpp"
#include "analyses/SteadyRun.hpp"
#include "core/Error.hpp"
#include "core/FatigueMaterial.hpp"
#include "elements/HermiteFeLink.hpp"
#include "elements/LumpedFdLink.hpp"

namespace flexlink {
namespace {

namespace fs = std::filesystem;

std::string shipped(const std::string& name) { return FLEXLINK_SOURCE_DIR "/input/" + name; }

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

Eigen::VectorXd static_solution(const LinkElement& e) {
  std::vector<double> v(e.pattern().size());
  e.values(0, 0, 1, v.data());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(e.dofs(), e.dofs());
  for (std::size_t k = 0; k < v.size(); ++k) K(e.pattern()[k].first, e.pattern()[k].second) += v[k];
  Eigen::VectorXd f(e.dofs());
  e.load(f);
  return K.partialPivLu().solve(f);
}

// A pinned-pinned beam pushed towards +y by a uniform load q (the rigid acceleration -q / rho A
// along e_y) bows towards +y: its +y fibre is on the convex side, stretched, by q x (L - x) / 2 c / I
// (simple beam), the -y fibre compressed by as much. Both elements, through fibre_stress().
TEST(FatigueAnalysis, FibreStressSignUnderAUniformLoad) {
  const double L = 0.6, g = 50;
  LinkMotion m;
  m.origin_acc = Eigen::Vector2d(0, -g);
  auto check = [&](LinkElement& e, double tolerance) {
    const LinkSpec s = bar(L, 0, 0);
    const double q = s.mass / L * g, c_over_i = s.fibre_distance / s.I;
    e.set_geometric_stiffness(false);
    e.update(m, {});
    StationOutput out;
    e.output(static_solution(e), kDeflection | kStress | kAxialStress, out);
    int checked = 0;
    for (int i = 0; i < e.station_count(); ++i) {
      const double x = e.stations()[i];
      if (x < 0.2 * L || x > 0.8 * L) continue;
      const double exact = q * x * (L - x) / 2 * c_over_i;
      EXPECT_GT(out.deflection[i], 0) << "station " << i;  // bowed towards +y
      EXPECT_NEAR(fibre_stress(out, i, true), exact, tolerance * exact) << "station " << i;
      EXPECT_NEAR(fibre_stress(out, i, false), -exact, tolerance * exact) << "station " << i;
      ++checked;
    }
    EXPECT_GT(checked, 5);
  };
  HermiteFeLink fe(bar(L, 20, 0));
  check(fe, 3e-3);  // nodal moments: the mean of the elements' end values, error q h^2 / 12
  LumpedFdLink fd(bar(L, 0, 40));
  check(fd, 3e-3);
}

// A link spinning about its start hinge is in pure tension: both fibres carry N/A > 0.
TEST(FatigueAnalysis, FibreStressOfAnAxialLoadIsTheSameAtBothFibres) {
  LinkMotion m;
  m.omega = 40;
  HermiteFeLink e(bar(0.5, 4, 0));
  HermiteFeEnd start, end;
  end.translation = HermiteFeEnd::Translation::slide;  // the far end free along the chord
  e.set_ends(start, end);
  e.set_geometric_stiffness(false);
  e.update(m, {});
  StationOutput out;
  e.output(static_solution(e), kStress | kAxialStress, out);
  for (int i = 0; i + 1 < e.station_count(); ++i) {
    EXPECT_GT(fibre_stress(out, i, true), 0);
    EXPECT_NEAR(fibre_stress(out, i, true), fibre_stress(out, i, false), 1e-9 * fibre_stress(out, i, true));
  }
}

// The shipped Ellenbroek slider-crank with fatigue properties given on the command line (test
// numbers, not material data: an endurance limit low enough for the rod's stresses to damage it).
std::vector<std::string> fatigue_keys(const std::string& rule = "goodman", double endurance = 2e6) {
  return {"mechanism.material.ultimate_strength=400e6", "mechanism.material.yield_strength=300e6",
          "mechanism.material.endurance_limit=" + std::to_string(endurance),
          "mechanism.material.basquin={sigma_f: 700e6, b: -0.1}", "fatigue={mean_stress: " + rule + "}",
          "damping.rayleigh_stiffness=1e-5"};
}

TEST(FatigueAnalysis, MaterialKeysAreReadWithTheMarinFactors) {
  std::vector<std::string> o = fatigue_keys();
  o[2] = "mechanism.material.marin={raw_endurance_limit: 4e6, surface: 0.8, size: 0.9, reliability: 0.814}";
  const Scene s = load_scene(shipped("slider_crank_ellenbroek.yaml"), o);
  const FatigueMaterial f = link_fatigue_material(s.mechanism, "rod");
  EXPECT_EQ(f.ultimate_strength, 400e6);
  EXPECT_EQ(f.raw_endurance_limit, 4e6);
  EXPECT_EQ(f.marin[0], 0.8);
  EXPECT_EQ(f.marin[2], 1.0);
  EXPECT_EQ(fatigue_mean_stress(s.root), "goodman");
  const FatigueSummary r = fatigue_cycle(s, {});
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_FALSE(r.links[0].assessed);  // the rigid crank
  EXPECT_EQ(r.links[1].endurance_limit, 0.8 * 0.9 * 1 * 1 * 0.814 * 1 * 4e6);
}

// Reads a CSV file of flexlink's: header names, rows of numbers.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  }
};
Table read_csv(const fs::path& p) {
  Table t;
  std::ifstream in(p);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (!l.empty() && l.back() == ',') f.push_back("");
    return f;
  };
  std::getline(in, line);
  t.names = split(line);
  while (std::getline(in, line)) t.rows.push_back(split(line));
  return t;
}

// The test's own count: the 4-point rule on the period's reversals taken as a closed loop (the
// period's own reversals, the wrap-around included), a cycle (p1, p2) removed wherever its range is
// no larger than its two neighbours', the last two reversals one cycle. Returns (amplitude, mean).
std::vector<std::pair<double, double>> loop_cycles(std::vector<double> x) {
  // Reversals of the closed loop: drop repeats, then points between neighbours on a monotone run.
  std::vector<double> r;
  for (double v : x)
    if (r.empty() || v != r.back()) r.push_back(v);
  while (r.size() > 1 && r.front() == r.back()) r.pop_back();
  bool changed = true;
  while (changed && r.size() > 2) {
    changed = false;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double a = r[(i + r.size() - 1) % r.size()], b = r[i], c = r[(i + 1) % r.size()];
      if ((b - a) * (c - b) >= 0) {  // not a reversal
        r.erase(r.begin() + static_cast<long>(i));
        changed = true;
        break;
      }
    }
  }
  std::vector<std::pair<double, double>> cycles;
  while (r.size() >= 4) {
    bool found = false;
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n && !found; ++i) {
      const double p0 = r[i], p1 = r[(i + 1) % n], p2 = r[(i + 2) % n], p3 = r[(i + 3) % n];
      const double inner = std::abs(p2 - p1);
      if (inner <= std::abs(p1 - p0) && inner <= std::abs(p3 - p2)) {
        cycles.emplace_back(inner / 2, (p1 + p2) / 2);
        const std::size_t a = (i + 1) % n, b = (i + 2) % n;
        r.erase(r.begin() + static_cast<long>(std::max(a, b)));
        r.erase(r.begin() + static_cast<long>(std::min(a, b)));
        found = true;
      }
    }
    if (!found) ADD_FAILURE() << "no closed range";
    if (!found) break;
  }
  if (r.size() == 2) cycles.emplace_back(std::abs(r[1] - r[0]) / 2, (r[0] + r[1]) / 2);
  return cycles;
}

TEST(FatigueAnalysis, DamagePerRevolutionIsTheSumOverTheSteadyCyclesRainflow) {
  const double Su = 400e6, Se = 2e6, sigma_f = 700e6, b = -0.1;
  std::vector<std::string> o = fatigue_keys("goodman", Se);
  o.push_back("output={fields: [stress, axial_stress], every: 1}");
  const Scene scene = load_scene(shipped("slider_crank_ellenbroek.yaml"), o);
  const fs::path steady_dir = test::fresh_dir("steady"), fatigue_dir = test::fresh_dir("fatigue");
  steady_scene(scene, steady_dir, {});
  const FatigueSummary f = fatigue_scene(scene, fatigue_dir, {});
  const Table stress = read_csv(steady_dir / "stress.csv"), axial = read_csv(steady_dir / "axial_stress.csv");
  const Table result = read_csv(fatigue_dir / "fatigue.csv");
  ASSERT_EQ(stress.rows.size(), static_cast<std::size_t>(f.cycle.steps + 1));
  ASSERT_EQ(result.rows.size(), 2u * 21);
  double largest = 0;
  int damaged = 0;
  for (const auto& row : result.rows) {
    const std::string column = row[result.column("link")] + "." + row[result.column("point")];
    const bool top = row[result.column("fibre")] == "top";
    const int cs = stress.column(column), ca = axial.column(column);
    ASSERT_LT(cs, static_cast<int>(stress.names.size())) << column;
    std::vector<double> h;
    for (std::size_t k = 0; k + 1 < stress.rows.size(); ++k) {  // the last row closes the cycle
      const double bending = std::stod(stress.rows[k][cs]), n_over_a = std::stod(axial.rows[k][ca]);
      h.push_back(top ? n_over_a - bending : n_over_a + bending);
    }
    double damage = 0;
    for (const auto& [amplitude, mean] : loop_cycles(h)) {
      const double ar = mean > 0 ? amplitude / (1 - mean / Su) : amplitude;  // Goodman
      if (ar > Se) damage += 1 / (0.5 * std::pow(ar / sigma_f, 1 / b));       // Basquin
    }
    const double computed = std::stod(row[result.column("damage_per_revolution")]);
    if (damage > 0) ++damaged;
    EXPECT_NEAR(computed, damage, 1e-12 * damage) << column << (top ? " top" : " bottom");
    largest = std::max(largest, damage);
  }
  EXPECT_GT(damaged, 30);  // the case is not all below the endurance limit
  ASSERT_TRUE(f.links[1].has_life);
  EXPECT_NEAR(f.links[1].damage_per_revolution, largest, 1e-12 * largest);
  EXPECT_NEAR(f.links[1].life_revolutions, 1 / largest, 1e-12 / largest);
  EXPECT_NEAR(f.links[1].life_hours, f.cycle.period / largest / 3600, 1e-12 * f.cycle.period / largest / 3600);
  // summary.json is last and names the file.
  const std::string summary = test::read_file(fatigue_dir / "summary.json");
  EXPECT_NE(summary.find("\"min_safety_factor\""), std::string::npos);
  EXPECT_NE(summary.find("\"name\": \"fatigue.csv\""), std::string::npos);
  EXPECT_EQ(summary.find("inf"), summary.find("infinite_life"));  // no Inf or NaN
  EXPECT_EQ(summary.find("nan"), std::string::npos);
}

// In the quasi-static range (crank speed far below the rod's first frequency, 829 rad/s) every
// stress is a rigid-body inertia load, proportional to omega^2; SWT's sigma_ar is proportional to
// the stresses, so Basquin's N = (1/2) (sigma_ar / sigma_f)^(1/b) gives life(2 omega) / life(omega)
// = 4^(1/b). The dynamic part departs from omega^2 by about (omega / 829)^2 (3.7e-4 at 16 rad/s),
// which the exponent 1/b = -10 multiplies by 20 in the life: 0.75 %.
TEST(FatigueAnalysis, LifeScalesAsBasquinPredictsWithSpeed) {
  const double b = -0.1;
  auto life_at = [&](double omega) {
    std::vector<std::string> o = fatigue_keys("swt", 1);
    o.push_back("mechanism.drive.omega=" + std::to_string(omega));
    o.push_back("time={revolutions: 1, steps_per_revolution: 720}");
    const FatigueSummary f = fatigue_cycle(load_scene(shipped("slider_crank_ellenbroek.yaml"), o), {});
    EXPECT_TRUE(f.links[1].has_life);
    return std::pair(f.links[1].life_revolutions, f.links[1].max_abs_stress);
  };
  const auto [life8, stress8] = life_at(8);
  const auto [life16, stress16] = life_at(16);
  EXPECT_NEAR(stress16 / stress8, 4, 4 * 1e-3);
  const double predicted = std::pow(4.0, 1 / b);
  EXPECT_NEAR(life16 / life8, predicted, 0.01 * predicted);
}

// Inside the rod's first parametric-instability zone (flexlink sweep: 360-370 rad/s with geometric
// stiffness, Newmark, 200 steps per revolution) the steady cycle exists but is not what the machine
// does: no life, said so in summary.json, no rows.
TEST(FatigueAnalysis, UnstableSpeedHasNoLife) {
  std::vector<std::string> o = fatigue_keys();
  o.back() = "damping.rayleigh_stiffness=0";
  o.push_back("mechanism.drive.omega=365");
  CycleOptions c;
  c.steps_per_revolution = 200;
  const Scene scene = load_scene(shipped("slider_crank_ellenbroek.yaml"), o);
  const fs::path dir = test::fresh_dir("out");
  const FatigueSummary f = fatigue_scene(scene, dir, c);
  EXPECT_EQ(f.links[1].verdict, "parametrically unstable");
  EXPECT_FALSE(f.links[1].has_life);
  EXPECT_NE(no_life_reason(f.links[1]).find("parametrically unstable"), std::string::npos);
  EXPECT_TRUE(f.points.empty());
  const std::string summary = test::read_file(dir / "summary.json");
  EXPECT_NE(summary.find("\"no_life\": \"no fatigue life at this speed"), std::string::npos);
  EXPECT_EQ(summary.find("life_revolutions"), std::string::npos);
}

// The sweep's rows are the single-speed analysis at each speed, and do not depend on the threads.
TEST(FatigueAnalysis, SweepRowsAreTheSingleSpeedResults) {
  const std::string file = shipped("slider_crank_fatigue.yaml");
  const std::vector<double> speeds{62.83185307179586, 125.66370614359172};
  const fs::path one = test::fresh_dir("one"), two = test::fresh_dir("two");
  const auto results = fatigue_sweep_scene(file, {}, one, speeds, 1, {});
  fatigue_sweep_scene(file, {}, two, speeds, 2, {});
  EXPECT_EQ(test::read_file(one / "fatigue_sweep.csv"), test::read_file(two / "fatigue_sweep.csv"));
  const Table t = read_csv(one / "fatigue_sweep.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    const FatigueSummary f = fatigue_cycle(load_scene(file, {"mechanism.drive.omega=" + fmt::format("{:.17g}", speeds[k])}), {});
    const LinkFatigue& rod = f.links[1];
    EXPECT_EQ(std::stod(t.rows[k][t.column("rod.min_safety_factor")]), rod.min_safety_factor);
    EXPECT_EQ(std::stoi(t.rows[k][t.column("rod.critical_point")]), rod.critical_point);
    EXPECT_EQ(results[k].result.links[1].damage_per_revolution, rod.damage_per_revolution);
    EXPECT_EQ(t.rows[k][t.column("rod.life")], k == 0 ? "infinite" : "finite");  // 600 rpm: n = 4.7; 1200 rpm: n = 0.80
    if (k == 1) EXPECT_EQ(std::stod(t.rows[k][t.column("rod.life_revolutions")]), rod.life_revolutions);
  }
}

// --report: per link with a life its three charts (the critical point's cycle, the rainflow
// histogram, the mean-stress diagram with a dot per point and fibre), listed in summary.json.
TEST(FatigueAnalysis, ReportHasTheThreeChartsPerLink) {
  const Scene scene = load_scene(shipped("slider_crank_fatigue.yaml"), {"mechanism.drive.omega=125.66370614359172"});
  CycleOptions c;
  c.report = true;
  const fs::path dir = test::fresh_dir("out");
  fatigue_scene(scene, dir, c);
  const std::string html = test::read_file(dir / "report.html");
  auto count = [&](const std::string& what) {
    int n = 0;
    for (std::size_t at = html.find(what); at != std::string::npos; at = html.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<svg"), 3);
  EXPECT_EQ(count("class=\"plot fatigue-goodman\""), 1);
  EXPECT_GE(count("<circle"), 40);  // 20 points x 2 fibres, and the critical point's marker
  EXPECT_EQ(count("NaN"), 0);
  EXPECT_NE(test::read_file(dir / "summary.json").find("\"name\": \"report.html\""), std::string::npos);
}

TEST(FatigueAnalysis, MissingPropertiesAreNamed) {
  const Scene scene = load_scene(shipped("slider_crank_ellenbroek.yaml"));
  try {
    fatigue_cycle(scene, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("slider_crank_ellenbroek.yaml:14:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("needs endurance_limit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexlink
