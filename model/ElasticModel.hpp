#pragma once
// The elastic model: the link elements, the DofMap that numbers their DOFs globally, and the
// mechanism that gives their rigid motion, as one SecondOrderSystem M u'' + C u' + K(t) u = F(t).
//
// Assembly adds every element's entries through the DofMap into one compressed-column pattern
// (scatter-add; two elements may own one global DOF, as links sharing a hinge DOF will). The
// pattern and the position of every element entry in it are built once; assemble() only writes
// values. Fast path: an element whose entries are a consecutive run of the value array and touch
// no entry of another element writes straight into H (the lumped_fd links of every mechanism
// today: their blocks are independent under rigid-reaction coupling). The block finder and the
// banded solver work from the pattern and see the same matrix as before.
//
// set_time(t) asks the mechanism for the rigid state at t and hands every element its link's
// motion and coupling (element k is link k of the mechanism).
#include <memory>
#include <string>
#include <vector>

#include "core/DofMap.hpp"
#include "core/SecondOrderSystem.hpp"
#include "elements/LinkElement.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

class ElasticModel final : public SecondOrderSystem {
 public:
  // elements[k] belongs to the mechanism's link k; dofs has one entry per element with its local
  // DOF count. Rayleigh damping C = a M + b K_e and the geometric-stiffness switch are passed to
  // every element. Throws Error when the counts disagree.
  ElasticModel(std::shared_ptr<const Mechanism> mechanism, std::vector<std::unique_ptr<LinkElement>> elements,
               DofMap dofs, double rayleigh_mass, double rayleigh_stiffness, bool geometric_stiffness = true);
  // The same with every element's DOFs in its own consecutive block, in link order (no sharing).
  ElasticModel(std::shared_ptr<const Mechanism> mechanism, std::vector<std::unique_ptr<LinkElement>> elements,
               double rayleigh_mass, double rayleigh_stiffness, bool geometric_stiffness = true);

  Eigen::Index size() const override { return dofs_.size(); }
  bool symmetric() const override { return symmetric_; }
  void set_time(double t) override;
  double time() const override { return rigid_.t; }
  const SparseMatrix& pattern() const override { return pattern_; }
  void assemble(double cM, double cC, double cK, SparseMatrix& H) const override;
  void apply(double cM, double cC, double cK, const Vector& x, Vector& y) const override;
  void load(Vector& F) const override;
  std::uint64_t matrix_revision() const override { return revision_; }
  bool has_damping() const override { return damped_; }
  bool mass_is_diagonal() const override { return mass_diagonal_; }
  // M times a vector of ones, as the default, with the ones kept: explicit schemes and the steady
  // state's mass product ask for it every step.
  void mass_diagonal(Vector& d) const override;
  // M, C = a M + b K_e and K_e as assembled at construction, before any element's first update()
  // (every element's time-varying part is zero until then).
  bool constant_part(double cM, double cC, double cK, SparseMatrix& H) const override;

  // Evaluates the rigid state for a drive value (any crank angle, no drive law involved) and
  // updates the elements; time() is then drive.t. set_time(t) is set_drive(drive law at t).
  void set_drive(const DriveValue& drive);

  const RigidState& rigid() const { return rigid_; }
  const Mechanism& mechanism() const { return *mechanism_; }
  const std::shared_ptr<const Mechanism>& shared_mechanism() const { return mechanism_; }
  const DofMap& dof_map() const { return dofs_; }
  int element_count() const { return static_cast<int>(elements_.size()); }
  const LinkElement& element(int k) const { return *elements_[k]; }
  // First global DOF of element k when its DOFs are consecutive and its own (no sharing), else -1.
  int offset(int k) const { return first_[k]; }
  // The elements with DOFs whose global DOFs lie in [first, first + count), in element order: the
  // links of one diagonal block of the pattern (core/DiagonalBlocks), one unless links share DOFs.
  std::vector<int> elements_in(int first, int count) const;
  // Their names joined by '+' ("crank+coupler+rocker" for finite-element links sharing hinges),
  // or "DOFs a..b" (1-based) when no element's DOFs are there.
  std::string elements_name(int first, int count) const;
  // Element k's local DOF values out of a global vector u (size()).
  void local_values(int k, const Vector& u, Eigen::VectorXd& out) const;

 private:
  void update_elements();
  // global[indices of element k] += local: the scatter-add of a local vector (size e.dofs()).
  void add_local(int k, const Eigen::VectorXd& local, Vector& global) const;

  std::shared_ptr<const Mechanism> mechanism_;
  std::vector<std::unique_ptr<LinkElement>> elements_;
  DofMap dofs_;
  RigidState rigid_;
  bool symmetric_ = true, damped_ = false, mass_diagonal_ = true;
  std::uint64_t revision_ = 0;
  SparseMatrix pattern_;
  mutable Vector ones_;  // mass_diagonal()'s
  std::vector<std::vector<int>> position_;  // per element: index into valuePtr per pattern entry
  std::vector<int> contiguous_;             // per element: first index if its entries are
                                            // consecutive in valuePtr and its own, else -1
  std::vector<char> shared_value_;          // per value: written by more than one element
  std::vector<int> shared_values_;          // those values (zeroed before the scatter-add)
  std::vector<char> simple_;                // per element: DOFs consecutive and its own
  std::vector<int> first_;                  // per element: its first global DOF when simple, else -1
                                            // (found once: apply/load/local_values run every step)
  bool all_simple_ = true;
  mutable std::vector<double> scratch_;
  mutable Eigen::VectorXd xs_, ys_;
  double damp_a_ = 0, damp_b_ = 0;
  SparseMatrix mass0_, stiffness0_;  // M and K_e, values in pattern_'s structure
};

}  // namespace flexlink
