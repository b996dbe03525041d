#pragma once
// Sparse Hermitian matrices of n x n quaternion blocks (each block a left multiplication), kept
// as the equivalent complex 2n x 2n matrix: CHOLMOD factors that about 3x faster than the real
// 4n x 4n form (half the unknowns, a quarter of the nonzeros), and inverse iteration runs the
// same iterates (docs/design.md#complex-form). A quaternion x = x1 + x2 j (x1 = a + bi,
// x2 = c + di) is the complex pair (x1, conj x2); left multiplication by p = p1 + p2 j is then
// the complex block [[p1, −p2], [conj p2, conj p1]].
//
// The pattern is fixed at construction, so a flow step writes its values straight into the
// CSC arrays that CHOLMOD analysed once (no triplets, no sorting).
#include <complex>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "geometry/quaternion.h"

namespace bonnet {

using ComplexSparse = Eigen::SparseMatrix<std::complex<double>>;

/// The complex pairs (2n) of the quaternions of a real 4n vector [a b c d ...], and back.
Eigen::VectorXcd to_complex(const Eigen::VectorXd& x);
Eigen::VectorXd to_real(const Eigen::VectorXcd& y);

/// Quaternion i of a complex 2n vector.
inline Quaternion quaternion_at(const Eigen::VectorXcd& y, Eigen::Index i) {
  const std::complex<double> x1 = y[2 * i], x2 = std::conj(y[2 * i + 1]);
  return {x1.real(), x1.imag(), x2.real(), x2.imag()};
}

/// Writes quaternion q into slot i of a complex 2n vector.
inline void set_quaternion(Eigen::VectorXcd& y, Eigen::Index i, const Quaternion& q) {
  y[2 * i] = {q.a, q.b};
  y[2 * i + 1] = {q.c, -q.d};
}

class QuaternionMatrix {
 public:
  /// n x n blocks; the pattern holds the diagonal and each pair of `blocks` in both orders
  /// (duplicates merged). Values start at zero.
  QuaternionMatrix(int n, const std::vector<std::pair<int, int>>& blocks);

  int size() const { return n_; }  ///< n, the number of block rows
  /// The slot of block (i, j); throws std::out_of_range when it is not in the pattern.
  int slot(int i, int j) const;
  void set_zero();
  void add(int slot, const Quaternion& q) { values_[slot] = values_[slot] + q; }
  void add(int slot, double real) { values_[slot].a += real; }
  const Quaternion& value(int slot) const { return values_[slot]; }

  /// The complex 2n x 2n matrix of the current values. The caller keeps the blocks Hermitian
  /// (block (j, i) the conjugate of block (i, j)); the pattern never changes.
  const ComplexSparse& complex();

 private:
  int n_;
  std::vector<int> col_start_;      // n + 1: slots of block column j are [col_start_[j], ..)
  std::vector<int> rows_;           // block row of each slot, sorted within a column
  std::vector<Quaternion> values_;  // per slot
  std::vector<int> pos_;            // per slot: its first value in complex column 2j (2j + 1 next)
  ComplexSparse matrix_;
};

}  // namespace bonnet
