#include "core/LinearSolver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>

#include "core/Error.hpp"

namespace flexlink {

namespace {

// Adapts one of Eigen's sparse factorizations (analyzePattern / factorize / solve / info).
template <class Factorization>
class EigenSparseSolver final : public LinearSolver {
 public:
  EigenSparseSolver(std::string name, bool spd) : name_(std::move(name)), spd_(spd) {}
  std::string name() const override { return name_; }
  bool needs_spd() const override { return spd_; }
  void analyze(const SparseMatrix& A) override { f_.analyzePattern(A); }
  void factorize(const SparseMatrix& A) override {
    f_.factorize(A);
    ++factorizations_;
    if (f_.info() != Eigen::Success)
      throw NumericalError(name_ + (spd_ ? ": the matrix is not positive definite"
                                          : ": the matrix is singular"));
  }
  void solve(const Vector& b, Vector& x) override { x = f_.solve(b); }

 private:
  std::string name_;
  bool spd_;
  Factorization f_;
};

class DenseSolver final : public LinearSolver {
 public:
  std::string name() const override { return "dense"; }
  bool needs_spd() const override { return false; }
  void analyze(const SparseMatrix&) override {}
  void factorize(const SparseMatrix& A) override {
    dense_ = A;
    lu_.compute(dense_);
    ++factorizations_;
    if (!(std::abs(lu_.determinant()) > 0)) throw NumericalError("dense: the matrix is singular");
  }
  void solve(const Vector& b, Vector& x) override { x = lu_.solve(b); }

 private:
  Eigen::MatrixXd dense_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

using Cholmod = EigenSparseSolver<Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower>>;
using Umfpack = EigenSparseSolver<Eigen::UmfPackLU<SparseMatrix>>;
using SparseLu = EigenSparseSolver<Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>>>;

class AutoSolver final : public LinearSolver {
 public:
  explicit AutoSolver(bool symmetric)
      : active_(symmetric ? std::unique_ptr<LinearSolver>(new Cholmod("cholmod", true))
                          : std::unique_ptr<LinearSolver>(new Umfpack("umfpack", false))) {}
  std::string name() const override { return active_->name() + note_ + " (auto)"; }
  bool needs_spd() const override { return false; }
  void analyze(const SparseMatrix& A) override {
    pattern_ = A;
    active_->analyze(A);
  }
  void factorize(const SparseMatrix& A) override {
    ++factorizations_;
    try {
      active_->factorize(A);
    } catch (const NumericalError&) {
      if (!active_->needs_spd()) throw;
      active_ = std::make_unique<Umfpack>("umfpack", false);
      note_ = ", after cholmod found H not positive definite";
      active_->analyze(pattern_);
      active_->factorize(A);
    }
  }
  void solve(const Vector& b, Vector& x) override { active_->solve(b, x); }

 private:
  std::unique_ptr<LinearSolver> active_;
  std::string note_;
  SparseMatrix pattern_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(const std::string& type, bool symmetric) {
  if (type == "auto") return std::make_unique<AutoSolver>(symmetric);
  if (type == "cholmod") {
    if (!symmetric)
      throw InputError("solver.type", "cholmod needs a symmetric system; the moment form is not (use umfpack)");
    return std::make_unique<Cholmod>("cholmod", true);
  }
  if (type == "umfpack") return std::make_unique<Umfpack>("umfpack", false);
  if (type == "sparse_lu") return std::make_unique<SparseLu>("sparse_lu", false);
  if (type == "dense") return std::make_unique<DenseSolver>();
  throw InputError("solver.type", "unknown solver '" + type + "'");
}

}  // namespace flexlink
