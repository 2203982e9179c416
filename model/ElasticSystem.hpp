#pragma once
// The mechanism's elastic equations as one SecondOrderSystem: block-diagonal over the links
// (rigid-reaction coupling makes the links independent given the rigid motion), each block
// contributed by its element. The global pattern and the positions of every element entry in it
// are built once; assemble() only writes values.
#include <vector>

#include "core/SecondOrderSystem.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

class ElasticSystem final : public SecondOrderSystem {
 public:
  // Rayleigh damping C = a M + b K_e and the geometric-stiffness switch are passed to every element.
  ElasticSystem(Mechanism& mechanism, double rayleigh_mass, double rayleigh_stiffness,
                bool geometric_stiffness = true);

  Eigen::Index size() const override { return mechanism_.dofs(); }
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
  // M, C = a M + b K_e and K_e as captured at construction (before any set_time()).
  bool constant_part(double cM, double cC, double cK, SparseMatrix& H) const override;

  const RigidState& rigid() const { return rigid_; }
  const Mechanism& mechanism() const { return mechanism_; }

 private:
  Mechanism& mechanism_;
  RigidState rigid_;
  bool symmetric_ = true, damped_ = false, mass_diagonal_ = true;
  std::uint64_t revision_ = 0;
  SparseMatrix pattern_;
  std::vector<std::vector<int>> position_;  // per element: index into valuePtr per pattern entry
  std::vector<int> contiguous_;             // per element: first index if its entries are
                                            // consecutive in valuePtr, else -1
  mutable std::vector<double> scratch_;
  double damp_a_ = 0, damp_b_ = 0;
  SparseMatrix mass0_, stiffness0_;  // M and K_e, values in pattern_'s structure
};

}  // namespace flexlink
