#pragma once
// The seed's concentrated-mass link ("lumped_fd"): N mass points m/N at x_j = (2j-1) l, 2l = L/N,
// pinned at both hinges of its chord frame, with finite-difference Euler-Bernoulli curvature on
// the non-uniform grid 0, x_1..x_N, L (docs/model.md derives every term). A stepped link or one
// with payloads has its grid from core/LinkLayout (per-point masses, EI per station).
//
// Two algebraically identical forms:
//  - LumpedFdLink (production, "load form"): the seed's moment equations left-multiplied by the
//    second difference B of the moment and row-scaled, giving
//        diag(m_j) v'' + C v' + [B diag(EI_j w_j) B + G(N) - diag(m_j) omega^2] v = F(t),
//    a diagonal mass and a symmetric pentadiagonal stiffness.
//  - LumpedFdMomentLink (reference, the seed literally): EI D2 v = M(v'', v), dense per link.
#include <Eigen/Dense>

#include "core/LinkSpec.hpp"
#include "elements/LinkElement.hpp"

namespace flexlink {

// Grid and material data shared by both forms. The grid follows the link's layout
// (core/LinkLayout.hpp): every piece between breaks (hinges, segment boundaries, payloads) holds
// its share of the N mass points as equal cells with a point at each cell's centre, and a payload
// inside the link is a mass point of its own. A uniform link without payloads is the seed's grid.
class LumpedFdGeometry {
 public:
  explicit LumpedFdGeometry(const LinkSpec& spec);

  int n() const { return n_; }
  // Grid spacing h_k between x_{k-1} and x_k, k = 1..N+1 (x_0 = 0, x_{N+1} = L): l at the ends, 2l
  // inside a piece of cells 2l wide.
  double h(int k) const { return h_[k]; }
  // w_i = 2 / (h_i + h_{i+1}): the weight that turns B (difference of slopes) into D2 = W B.
  double w(int i) const { return 2.0 / (h(i) + h(i + 1)); }
  double station_mass(int p) const { return m_[p]; }
  double station_EI(int p) const { return EI_[p]; }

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
  // v = 0) on the non-uniform grid, second order; moment: e.moment(); stress: moment c/I of the
  // station's section; axial force: the tension of the rigid motion -(N_p + N_{p+1})/2 at mass
  // point p, the mean of the two segments' (the link has no axial DOF: rigid loads only); axial
  // stress N/A and the combined stresses need every section's area.
  unsigned output_fields_of() const;
  void output_of(const LinkElement& e, Eigen::Ref<const Eigen::VectorXd> v, unsigned fields, StationOutput& out) const;

  std::string name_;
  int n_;
  double length_, mass_;     // mass_: the distributed mass (without payloads)
  double rigid_mass_, rigid_first_, rigid_second_;  // about the start hinge, payloads included
  double max_stress_factor_;
  bool fibres_ = false, areas_ = false;  // every section gives c / an area
  Eigen::VectorXd x_;        // stations (m)
  Eigen::VectorXd h_;        // h_[k], k = 1..N+1 (h_[0] unused)
  Eigen::VectorXd m_;        // mass of each station (kg)
  Eigen::VectorXd EI_;       // bending stiffness of each station (N m^2), see docs/model.md
  Eigen::VectorXd stress_factor_, area_;  // c/I (1/m^3) and A (m^2) of each station's section
  // Rotary inertia of the payloads: the couple -J theta'' of each, as the moment it makes at the
  // stations per unit -theta'' (moment form), and that moment's second difference B (load form).
  bool couples_ = false;
  Eigen::VectorXd couple_moment_, couple_load_;
  double start_payload_mass_ = 0;  // payload on the start hinge: its axial load enters N_0
  Eigen::VectorXd ay_;       // rigid transverse acceleration at the stations (m/s^2)
  Eigen::VectorXd axial_;    // N_0..N_N (N), see above
  Eigen::VectorXd dx_;       // rigid axial d'Alembert force D_xj at the stations (N)
  double omega2_ = 0;        // chord angular velocity squared
  double alpha_ = 0;         // chord angular acceleration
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
  // The grid (spacings, per-point masses and EI) for tests and tools.
  using LumpedFdGeometry::h;
  using LumpedFdGeometry::station_EI;
  using LumpedFdGeometry::station_mass;

  const std::string& name() const override { return name_; }
  int dofs() const override { return n_; }
  double length() const override { return length_; }
  double mass() const override { return rigid_mass_; }
  double first_moment() const override { return rigid_first_; }
  double second_moment() const override { return rigid_second_; }
  const Eigen::VectorXd& stations() const override { return x_; }
  unsigned output_fields() const override { return output_fields_of(); }
  void output(Eigen::Ref<const Eigen::VectorXd> v, unsigned fields, StationOutput& out) const override {
    output_of(*this, v, fields, out);
  }
  double stress_per_moment() const override { return max_stress_factor_; }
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

  // Constant elastic stiffness B diag(EI w) B as band(i, d) = K(i, i+d-2), d = 0..4 (for tests).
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
  // The grid (spacings, per-point masses and EI) for tests and tools.
  using LumpedFdGeometry::h;
  using LumpedFdGeometry::station_EI;
  using LumpedFdGeometry::station_mass;

  const std::string& name() const override { return name_; }
  int dofs() const override { return n_; }
  double length() const override { return length_; }
  double mass() const override { return rigid_mass_; }
  double first_moment() const override { return rigid_first_; }
  double second_moment() const override { return rigid_second_; }
  const Eigen::VectorXd& stations() const override { return x_; }
  unsigned output_fields() const override { return output_fields_of(); }
  void output(Eigen::Ref<const Eigen::VectorXd> v, unsigned fields, StationOutput& out) const override {
    output_of(*this, v, fields, out);
  }
  double stress_per_moment() const override { return max_stress_factor_; }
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
