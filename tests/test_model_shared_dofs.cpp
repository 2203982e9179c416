// The elastic model's scatter-add path: two elements that share a global DOF (as links sharing a
// hinge DOF will). The assembled H, apply() and load() are checked against a hand-assembled
// system, and an integrator run on the model matches the same run on the hand-assembled matrices.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "DenseTestSystem.hpp"
#include "core/DofMap.hpp"
#include "integrators/Newmark.hpp"
#include "mechanisms/Mechanism.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {
namespace {

// Two DOFs: masses m0, m1 (diagonal), a spring k between them and grounding springs g0, g1;
// constant loads f. Its full 2x2 pattern in column-major order.
class TwoDofElement final : public LinkElement {
 public:
  TwoDofElement(std::string name, double m0, double m1, double k, double g0, double g1, double f0, double f1)
      : name_(std::move(name)), x_(Eigen::Vector2d(0.25, 0.75)) {
    M_ << m0, 0, 0, m1;
    K_ << k + g0, -k, -k, k + g1;
    f_ << f0, f1;
  }
  const std::string& name() const override { return name_; }
  int dofs() const override { return 2; }
  double length() const override { return 1.0; }
  double mass() const override { return M_.trace(); }
  double first_moment() const override { return M_(0, 0) * x_[0] + M_(1, 1) * x_[1]; }
  double second_moment() const override { return M_(0, 0) * x_[0] * x_[0] + M_(1, 1) * x_[1] * x_[1]; }
  const Eigen::VectorXd& stations() const override { return x_; }
  unsigned output_fields() const override { return kDeflection; }
  void output(Eigen::Ref<const Eigen::VectorXd> v, unsigned fields, StationOutput& out) const override {
    if (fields & kDeflection) out.deflection = v;
  }
  void set_damping(double, double) override {}
  bool is_symmetric() const override { return true; }
  bool mass_is_diagonal() const override { return true; }
  void set_geometric_stiffness(bool) override {}
  bool update(const LinkMotion&, const LinkCoupling&) override {
    const bool first = first_;
    first_ = false;
    return first;
  }
  const std::vector<std::pair<int, int>>& pattern() const override { return pattern_; }
  void values(double cM, double cC, double cK, double* out) const override {
    (void)cC;
    const Eigen::Matrix2d H = cM * M_ + cK * K_;
    for (std::size_t q = 0; q < pattern_.size(); ++q) out[q] = H(pattern_[q].first, pattern_[q].second);
  }
  void apply(double cM, double, double cK, Eigen::Ref<const Eigen::VectorXd> x,
             Eigen::Ref<Eigen::VectorXd> y) const override {
    y = (cM * M_ + cK * K_) * x;
  }
  void load(Eigen::Ref<Eigen::VectorXd> f) const override { f = f_; }
  double stress_per_moment() const override { return 0; }
  void moment(Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd> out) const override { out.setZero(); }

 private:
  std::string name_;
  Eigen::VectorXd x_;
  Eigen::Matrix2d M_, K_;
  Eigen::Vector2d f_;
  bool first_ = true;
  std::vector<std::pair<int, int>> pattern_{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
};

// Two links at rest: the elements need a rigid state, nothing moves.
class StillMechanism final : public Mechanism {
 public:
  explicit StillMechanism(std::vector<LinkInertia> links) : Mechanism(std::move(links), constant_speed_law(0, 0)) {}
  std::string type() const override { return "still"; }
  std::string describe() const override { return "still"; }
  std::vector<std::string> hinge_names() const override { return {}; }
  using Mechanism::evaluate;
  void evaluate(const DriveValue& d, RigidState& out) const override { begin_state(d, out, 0); }
};

struct SharedModel {
  std::unique_ptr<ElasticModel> model;
  Eigen::MatrixXd M, K;
  Eigen::VectorXd F;
};

// Element a owns globals 0, 1; element b's local 0 is a's local 1 (global 1), its local 1 is global 2.
SharedModel shared_model() {
  std::vector<std::unique_ptr<LinkElement>> elements;
  elements.push_back(std::make_unique<TwoDofElement>("a", 1.0, 2.0, 100.0, 10.0, 0.0, 1.0, -0.5));
  elements.push_back(std::make_unique<TwoDofElement>("b", 3.0, 0.5, 40.0, 0.0, 25.0, 2.0, 0.75));
  DofMap dofs;
  dofs.add_element(2);
  dofs.add_element(2);
  dofs.share(0, 1, 1, 0);
  auto mech = std::make_shared<StillMechanism>(link_inertias(elements));
  SharedModel s;
  s.model = std::make_unique<ElasticModel>(mech, std::move(elements), dofs, 0.0, 0.0);
  // By hand: global DOF 1 carries a's second and b's first DOF.
  s.M = Eigen::Vector3d(1.0, 2.0 + 3.0, 0.5).asDiagonal();
  s.K.resize(3, 3);
  s.K << 110, -100, 0,   //
      -100, 100 + 40, -40,  //
      0, -40, 40 + 25;
  s.F = Eigen::Vector3d(1.0, -0.5 + 2.0, 0.75);
  return s;
}

TEST(DofMap, ShareMergesAndCompactsTheNumbering) {
  DofMap d;
  EXPECT_EQ(d.add_element(3), 0);
  EXPECT_EQ(d.add_element(0), 1);  // a rigid link
  EXPECT_EQ(d.add_element(2), 2);
  EXPECT_EQ(d.size(), 5);
  d.share(0, 2, 2, 0);
  EXPECT_EQ(d.size(), 4);
  EXPECT_EQ(d.indices(0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(d.indices(2), (std::vector<int>{2, 3}));
  EXPECT_EQ(d.owners(2), 2);
  EXPECT_FALSE(d.exclusive(0));
  EXPECT_TRUE(d.exclusive(1));
  EXPECT_EQ(d.consecutive_from(2), 2);
  EXPECT_THROW(d.share(0, 3, 2, 0), std::invalid_argument);
}

TEST(ElasticModel, SharedDofIsScatterAddedLikeTheHandAssembledMatrix) {
  SharedModel s = shared_model();
  ElasticModel& m = *s.model;
  ASSERT_EQ(m.size(), 3);
  m.set_time(0.0);
  EXPECT_EQ(m.offset(0), -1);  // shares a DOF: not on the fast path
  EXPECT_EQ(m.pattern().nonZeros(), 7);  // (0,0) (1,0) (0,1) (1,1) (2,1) (1,2) (2,2)
  for (const auto& [cM, cK] : {std::pair{1.0, 0.0}, std::pair{0.0, 1.0}, std::pair{4.0, 0.25}}) {
    SparseMatrix H = m.pattern();
    m.assemble(cM, 0.0, cK, H);
    const Eigen::MatrixXd expected = cM * s.M + cK * s.K;
    EXPECT_EQ((Eigen::MatrixXd(H) - expected).cwiseAbs().maxCoeff(), 0.0) << cM << " " << cK;
    // Assembling twice gives the same values (the shared entries are reset, not accumulated).
    m.assemble(cM, 0.0, cK, H);
    EXPECT_EQ((Eigen::MatrixXd(H) - expected).cwiseAbs().maxCoeff(), 0.0);
    const Vector x = Eigen::Vector3d(0.3, -1.2, 2.5);
    Vector y;
    m.apply(cM, 0.0, cK, x, y);
    EXPECT_LE((y - expected * x).cwiseAbs().maxCoeff(), 1e-13);
  }
  Vector F;
  m.load(F);
  EXPECT_EQ((F - s.F).cwiseAbs().maxCoeff(), 0.0);
  Eigen::VectorXd local;
  m.local_values(1, Eigen::Vector3d(7, 8, 9), local);
  EXPECT_EQ(local, Eigen::Vector2d(8, 9));
  Vector d;
  m.mass_diagonal(d);
  EXPECT_EQ((d - s.M.diagonal()).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ElasticModel, NewmarkOnTheSharedModelMatchesTheHandAssembledSystem) {
  SharedModel s = shared_model();
  const Eigen::MatrixXd K = s.K;
  const Eigen::VectorXd F = s.F;
  testing::DenseTestSystem reference(s.M, Eigen::MatrixXd::Zero(3, 3), [K](double) { return K; },
                                     [F](double) { return F; });
  Newmark a(0.25, 0.5), b(0.25, 0.5);
  auto sa = make_linear_solver("auto", true), sb = make_linear_solver("dense", true);
  State x, y;
  x.u = x.v = y.u = y.v = Vector::Zero(3);
  a.start(*s.model, *sa, x, true);
  b.start(reference, *sb, y, true);
  double scale = 0, diff = 0;
  const double dt = 0.01;
  for (int n = 0; n < 200; ++n) {
    a.step(*s.model, *sa, dt, x);
    b.step(reference, *sb, dt, y);
    scale = std::max(scale, y.u.cwiseAbs().maxCoeff());
    diff = std::max(diff, (x.u - y.u).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 1e-3);  // it moved: the loads excite the springs
  EXPECT_LE(diff, 1e-12 * scale);
  // The static equilibrium K u = F is the mean about which the undamped motion oscillates; the
  // shared DOF carries both elements' loads.
  const Vector u_static = K.lu().solve(F);
  EXPECT_GT(u_static[1], 0.0);
}

}  // namespace
}  // namespace flexlink
