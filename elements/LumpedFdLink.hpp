#pragma once
// The seed's concentrated-mass link ("lumped_fd"): N mass points m/N at x_j = (2j-1) l, 2l = L/N,
// pinned at both hinges of its chord frame, with finite-difference Euler-Bernoulli curvature on
// the non-uniform grid 0, x_1..x_N, L (docs/model.md derives every term).
//
// Two algebraically identical forms:
//  - LumpedFdLink (production, "load form"): the seed's moment equations left-multiplied by the
//    second difference B of the moment and row-scaled, giving
//        diag(m_j) v'' + C v' + [EI B W B + G(N) - diag(m_j) omega^2] v = F(t),
//    a diagonal mass and a symmetric pentadiagonal stiffness.
//  - LumpedFdMomentLink (reference, the seed literally): EI D2 v = M(v'', v), dense per link.
#include <Eigen/Dense>

#include "core/LinkSpec.hpp"
#include "elements/LinkElement.hpp"

namespace flexlink {

// Grid and material data shared by both forms.
class LumpedFdGeometry {
 public:
  explicit LumpedFdGeometry(const LinkSpec& spec);

  int n() const { return n_; }
  double l() const { return half_spacing_; }
  double point_mass() const { return point_mass_; }
  double EI() const { return EI_; }
  double stress_factor() const { return stress_factor_; }
  // Grid spacing h_k between x_{k-1} and x_k, k = 1..N+1 (x_0 = 0, x_{N+1} = L): l at the ends, 2l inside.
  double h(int k) const { return (k == 1 || k == n_ + 1) ? half_spacing_ : 2 * half_spacing_; }
  // w_i = 2 / (h_i + h_{i+1}): the weight that turns B (difference of slopes) into D2 = W B.
  double w(int i) const { return 2.0 / (h(i) + h(i + 1)); }

 protected:
  // Rigid chord-frame load data at the stations: transverse acceleration a_y and the axial force
  // N_k = Q_O + sum_{j<=k} D_xj of the segment right of station k (k = 0..N).
  void rigid_loads(const LinkMotion& motion, const LinkCoupling& coupling);
  // Shares of the point force on the two grid points around its station: the station moments of a
  // pinned beam are linear in the load position between two grid points, so W at a in
  // [x_k, x_{k+1}] gives the same moments at every station as (x_{k+1}-a)/h W at x_k and
  // (a-x_k)/h W at x_{k+1} (docs/mechanisms.md). Indices -1 and N stand for the hinges; with no
  // point force both shares sit on the hinges (nothing enters the mass points).
  struct PointShare {
    int left = -1, right = -1;  // point_share() sets right = N when there is no force
    double left_force = 0, right_force = 0;
  };
  PointShare point_share() const;
  // The same for a transverse force W at station a (the applied loads' station forces).
  PointShare share(double a, double W) const;

  // The output mapping both forms share (docs/yaml.md, "Output"): stations = mass points = DOFs.
  // deflection: the DOF value; slope: the three-point derivative of the grid's deflection (hinges
  // v = 0) on the non-uniform grid, second order; moment: e.moment(); stress: moment c/I; axial
  // force: the tension of the rigid motion -(N_p + N_{p+1})/2 at mass point p, the mean of the two
  // segments' (the link has no axial DOF: rigid loads only); axial stress N/A and the combined
  // stresses need the section's area.
  unsigned output_fields_of() const;
  void output_of(const LinkElement& e, Eigen::Ref<const Eigen::VectorXd> v, unsigned fields, StationOutput& out) const;

  std::string name_;
  int n_;
  double length_, mass_, half_spacing_, point_mass_, EI_, stress_factor_;
  double area_ = 0;          // m^2, 0 = not given (no axial stress)
  Eigen::VectorXd x_;        // stations (m)
  Eigen::VectorXd ay_;       // rigid transverse acceleration at the stations (m/s^2)
  Eigen::VectorXd axial_;    // N_0..N_N (N), see above
  Eigen::VectorXd dx_;       // rigid axial d'Alembert force D_xj at the stations (N)
  double omega2_ = 0;        // chord angular velocity squared
  double start_moment_ = 0;  // M(0)
  double point_force_ = 0, point_station_ = 0;  // transverse point force (N) and its station (m)
  std::vector<LinkCoupling::StationForce> station_forces_;  // applied loads (LinkCoupling)
  double damp_a_ = 0, damp_b_ = 0;
  bool geometric_ = true;   // centrifugal and axial-force stiffness on
  bool first_update_ = true;
};

class LumpedFdLink final : public LinkElement, private LumpedFdGeometry {
 public:
  explicit LumpedFdLink(const LinkSpec& spec);

  const std::string& name() const override { return name_; }
  int dofs() const override { return n_; }
  double length() const override { return length_; }
  double mass() const override { return mass_; }
  double first_moment() const override;
  double second_moment() const override;
  const Eigen::VectorXd& stations() const override { return x_; }
  unsigned output_fields() const override { return output_fields_of(); }
  void output(Eigen::Ref<const Eigen::VectorXd> v, unsigned fields, StationOutput& out) const override {
    output_of(*this, v, fields, out);
  }
  double stress_per_moment() const override { return stress_factor_; }
  void set_damping(double a, double b) override { damp_a_ = a, damp_b_ = b; }
  bool is_symmetric() const override { return true; }
  bool mass_is_diagonal() const override { return true; }
  void set_geometric_stiffness(bool on) override { geometric_ = on; }
  bool update(const LinkMotion& motion, const LinkCoupling& coupling) override;
  const std::vector<std::pair<int, int>>& pattern() const override { return pattern_; }
  void values(double cM, double cC, double cK, double* out) const override;
  void apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
             Eigen::Ref<Eigen::VectorXd> y) const override;
  void load(Eigen::Ref<Eigen::VectorXd> f) const override;
  void moment(Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> out) const override;

  // Constant elastic stiffness EI B W B as band(i, d) = K(i, i+d-2), d = 0..4 (for tests).
  const Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor>& elastic_band() const { return ke_; }

 private:
  // Time-varying tridiagonal part G(N) - m omega^2 as diagonal and super-diagonal.
  Eigen::VectorXd kt_diag_, kt_upper_;
  Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> ke_;
  std::vector<std::pair<int, int>> pattern_;
};

class LumpedFdMomentLink final : public LinkElement, private LumpedFdGeometry {
 public:
  explicit LumpedFdMomentLink(const LinkSpec& spec);

  const std::string& name() const override { return name_; }
  int dofs() const override { return n_; }
  double length() const override { return length_; }
  double mass() const override { return mass_; }
  double first_moment() const override;
  double second_moment() const override;
  const Eigen::VectorXd& stations() const override { return x_; }
  unsigned output_fields() const override { return output_fields_of(); }
  void output(Eigen::Ref<const Eigen::VectorXd> v, unsigned fields, StationOutput& out) const override {
    output_of(*this, v, fields, out);
  }
  double stress_per_moment() const override { return stress_factor_; }
  void set_damping(double a, double b) override { damp_a_ = a, damp_b_ = b; }
  bool is_symmetric() const override { return false; }
  bool mass_is_diagonal() const override { return false; }  // Green's-function mass, dense
  void set_geometric_stiffness(bool on) override { geometric_ = on; }
  bool update(const LinkMotion& motion, const LinkCoupling& coupling) override;
  const std::vector<std::pair<int, int>>& pattern() const override { return pattern_; }
  void values(double cM, double cC, double cK, double* out) const override;
  void apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
             Eigen::Ref<Eigen::VectorXd> y) const override;
  void load(Eigen::Ref<Eigen::VectorXd> f) const override;
  void moment(Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> out) const override;

 private:
  Eigen::MatrixXd green_;  // G_ij: moment at x_i of a unit transverse load at x_j, pinned beam
  Eigen::MatrixXd M_, Ke_, Kt_;
  Eigen::VectorXd F_;
  std::vector<std::pair<int, int>> pattern_;
};

}  // namespace flexlink
