#pragma once
// A link declared `rigid: true`: no elastic DOFs, so it adds nothing to M, C, K or F and costs
// nothing in the solve, but its mass still loads the rigid hinge reactions and the drive torque.
// Its mass is spread uniformly along the chord (a uniform rod): first moment m L / 2 and second
// moment m L^2 / 3 about the start hinge (a lumped_fd link of N points has m L^2 (4N^2-1)/(12N^2),
// which tends to the same value). Payloads add m_p, m_p x_p and m_p x_p^2 + J_p.
#include "core/LinkSpec.hpp"
#include "elements/LinkElement.hpp"

namespace flexlink {

class RigidLink final : public LinkElement {
 public:
  explicit RigidLink(const LinkSpec& spec);

  const std::string& name() const override { return name_; }
  int dofs() const override { return 0; }
  double length() const override { return length_; }
  double mass() const override { return mass_ + payload_mass_; }
  double first_moment() const override { return mass_ * length_ / 2 + payload_first_; }
  double second_moment() const override { return mass_ * length_ * length_ / 3 + payload_second_; }
  const Eigen::VectorXd& stations() const override { return none_; }
  unsigned output_fields() const override { return 0; }
  void output(Eigen::Ref<const Eigen::VectorXd>, unsigned, StationOutput&) const override {}
  void set_damping(double, double) override {}
  bool is_symmetric() const override { return true; }
  bool mass_is_diagonal() const override { return true; }  // no DOFs
  void set_geometric_stiffness(bool) override {}
  bool update(const LinkMotion&, const LinkCoupling&) override { return false; }  // no matrices
  const std::vector<std::pair<int, int>>& pattern() const override { return pattern_; }
  void values(double, double, double, double*) const override {}
  void apply(double, double, double, Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>) const override {}
  void load(Eigen::Ref<Eigen::VectorXd>) const override {}
  double stress_per_moment() const override { return 0; }
  void moment(Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>) const override {}

 private:
  std::string name_;
  double length_, mass_;
  double payload_mass_ = 0, payload_first_ = 0, payload_second_ = 0;
  Eigen::VectorXd none_;
  std::vector<std::pair<int, int>> pattern_;
};

}  // namespace flexlink
