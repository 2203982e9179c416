#include "analyses/FrozenModes.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "analyses/LowestModes.hpp"
#include "core/Error.hpp"

extern "C" {
// LAPACK: selected eigenvalues (and vectors) of the banded generalized symmetric-definite problem
// A x = lambda B x (reference LAPACK, Debian liblapack-dev).
void dsbgvx_(const char* jobz, const char* range, const char* uplo, const int* n, const int* ka, const int* kb,
             double* ab, const int* ldab, double* bb, const int* ldbb, double* q, const int* ldq, const double* vl,
             const double* vu, const int* il, const int* iu, const double* abstol, int* m, double* w, double* z,
             const int* ldz, double* work, int* iwork, int* ifail, int* info);
}

namespace flexlink {

double signed_frequency(double lambda) { return lambda >= 0 ? std::sqrt(lambda) : -std::sqrt(-lambda); }

namespace {

// Lower band storage (LAPACK 'L', ld = kd + 1) of the block of A with bandwidth kd.
std::vector<double> lower_band(const SparseMatrix& A, const DiagonalBlock& b, int kd) {
  const int ld = kd + 1;
  std::vector<double> band(static_cast<std::size_t>(ld) * b.size, 0.0);
  for (int j = b.offset; j < b.offset + b.size; ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      const int i = static_cast<int>(it.row()) - b.offset, c = j - b.offset;
      if (i >= c && i - c <= kd) band[static_cast<std::size_t>(i - c) + static_cast<std::size_t>(c) * ld] = it.value();
    }
  return band;
}

BlockModes banded_modes(const SparseMatrix& K, const SparseMatrix& M, const DiagonalBlock& b, int k, bool shapes,
                        bool mass_diagonal) {
  const int n = b.size, ka = b.lower, kb = mass_diagonal ? 0 : b.lower;
  std::vector<double> ab = lower_band(K, b, ka), bb = lower_band(M, b, kb);
  const int ldab = ka + 1, ldbb = kb + 1, ldq = shapes ? n : 1, ldz = shapes ? n : 1;
  std::vector<double> q(static_cast<std::size_t>(ldq) * (shapes ? n : 1)), w(n),
      z(static_cast<std::size_t>(ldz) * (shapes ? k : 1)), work(7 * static_cast<std::size_t>(n));
  std::vector<int> iwork(5 * static_cast<std::size_t>(n)), ifail(n);
  const int il = 1, iu = k;
  const double vl = 0, vu = 0, abstol = 0;  // abstol 0: LAPACK's default eps |T|
  int found = 0, info = 0;
  dsbgvx_(shapes ? "V" : "N", "I", "L", &n, &ka, &kb, ab.data(), &ldab, bb.data(), &ldbb, q.data(), &ldq, &vl, &vu, &il,
          &iu, &abstol, &found, w.data(), z.data(), &ldz, work.data(), iwork.data(), ifail.data(), &info);
  if (info != 0 || found != k)
    throw NumericalError(fmt::format("modes: the banded eigensolver failed on a block of {} DOFs (info {})", n, info));
  BlockModes out;
  out.block = b;
  out.omega.resize(k);
  for (int i = 0; i < k; ++i) out.omega[i] = signed_frequency(w[i]);
  if (shapes) out.shapes = Eigen::Map<Eigen::MatrixXd>(z.data(), n, k);  // dsbgvx: Z^T B Z = I
  return out;
}

BlockModes dense_modes(const SparseMatrix& K, const SparseMatrix& M, const DiagonalBlock& b, int k, bool shapes,
                       bool symmetric) {
  const Eigen::MatrixXd Kb = dense_block(K, b), Mb = dense_block(M, b);
  BlockModes out;
  out.block = b;
  out.omega.resize(k);
  if (symmetric) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(
        Kb, Mb, shapes ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
    if (es.info() == Eigen::Success) {
      for (int i = 0; i < k; ++i) out.omega[i] = signed_frequency(es.eigenvalues()[i]);
      if (shapes) out.shapes = es.eigenvectors().leftCols(k);  // Eigen: X^T M X = I
      return out;
    }
  }
  const Eigen::MatrixXd A = Mb.lu().solve(Kb);
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, shapes);
  if (es.info() != Eigen::Success)
    throw NumericalError(fmt::format("modes: the eigensolver failed on a block of {} DOFs", b.size));
  std::vector<int> order(b.size);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return es.eigenvalues()[x].real() < es.eigenvalues()[y].real(); });
  if (shapes) out.shapes.resize(b.size, k);
  for (int i = 0; i < k; ++i) {
    out.omega[i] = signed_frequency(es.eigenvalues()[order[i]].real());
    if (shapes) {
      Eigen::VectorXd x = es.eigenvectors().col(order[i]).real();
      const double norm2 = x.dot(Mb * x);
      out.shapes.col(i) = norm2 > 0 ? Eigen::VectorXd(x / std::sqrt(norm2)) : x;
    }
  }
  return out;
}

}  // namespace

std::vector<BlockModes> frozen_modes(const SecondOrderSystem& sys, const ModesOptions& o) {
  return frozen_modes(sys, o, ModesRun{});
}

std::vector<BlockModes> frozen_modes(const SecondOrderSystem& sys, const ModesOptions& o, const ModesRun& run) {
  if (o.count < 1) throw std::invalid_argument("frozen_modes: count must be at least 1");
  SparseMatrix M = sys.pattern(), K = sys.pattern();
  sys.assemble(1.0, 0.0, 0.0, M);
  sys.assemble(0.0, 0.0, 1.0, K);
  std::vector<BlockModes> out;
  for (const DiagonalBlock& b : diagonal_blocks(sys.pattern())) {
    if (run.interrupt) run.interrupt();
    const int k = std::min(o.count, b.size);
    if (b.size <= o.dense_limit || k >= b.size)
      out.push_back(dense_modes(K, M, b, k, o.shapes, sys.symmetric()));
    else if (sys.symmetric() && run.lapack_banded)
      out.push_back(banded_modes(K, M, b, k, o.shapes, sys.mass_is_diagonal()));
    else if (sys.symmetric()) {
      const LowestModes l = lowest_modes(K, M, b, k, o.shapes, run.interrupt);
      BlockModes m;
      m.block = b;
      m.omega.resize(k);
      for (int i = 0; i < k; ++i) m.omega[i] = signed_frequency(l.lambda[i]);
      m.shapes = l.shapes;
      out.push_back(std::move(m));
    } else
      throw NumericalError(fmt::format(
          "modes: a non-symmetric block of {} DOFs is above the dense limit {}; use the load form", b.size,
          o.dense_limit));
  }
  return out;
}

}  // namespace flexlink
