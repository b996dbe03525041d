#include "linalg/quaternion_matrix.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace bonnet {

Eigen::VectorXcd to_complex(const Eigen::VectorXd& x) {
  Eigen::VectorXcd y(x.size() / 2);
  for (Eigen::Index i = 0; i < x.size() / 4; ++i)
    set_quaternion(y, i, Quaternion::from_vector(x.segment<4>(4 * i)));
  return y;
}

Eigen::VectorXd to_real(const Eigen::VectorXcd& y) {
  Eigen::VectorXd x(2 * y.size());
  for (Eigen::Index i = 0; i < y.size() / 2; ++i)
    x.segment<4>(4 * i) = quaternion_at(y, i).vector();
  return x;
}

QuaternionMatrix::QuaternionMatrix(int n, const std::vector<std::pair<int, int>>& blocks) : n_(n) {
  std::vector<std::vector<int>> cols(n);
  for (int i = 0; i < n; ++i) cols[i].push_back(i);
  for (const auto& [i, j] : blocks) {
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw std::out_of_range("quaternion matrix: block (" + std::to_string(i) + ", " +
                              std::to_string(j) + ") outside " + std::to_string(n));
    cols[j].push_back(i);
    cols[i].push_back(j);
  }
  col_start_.assign(1, 0);
  for (auto& c : cols) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    rows_.insert(rows_.end(), c.begin(), c.end());
    col_start_.push_back(static_cast<int>(rows_.size()));
  }
  values_.assign(rows_.size(), Quaternion());
  // Complex column 2j (and 2j + 1) holds rows 2i, 2i + 1 of each block row i of block column j.
  matrix_.resize(2 * n, 2 * n);
  Eigen::VectorXi per_column(2 * n);
  for (int j = 0; j < n; ++j)
    per_column[2 * j] = per_column[2 * j + 1] = 2 * (col_start_[j + 1] - col_start_[j]);
  matrix_.reserve(per_column);
  for (int j = 0; j < n; ++j)
    for (int k : {0, 1})
      for (int s = col_start_[j]; s < col_start_[j + 1]; ++s) {
        matrix_.insert(2 * rows_[s], 2 * j + k) = 0.0;
        matrix_.insert(2 * rows_[s] + 1, 2 * j + k) = 0.0;
      }
  matrix_.makeCompressed();
  pos_.resize(rows_.size());
  for (int j = 0; j < n; ++j)
    for (int s = col_start_[j]; s < col_start_[j + 1]; ++s)
      pos_[s] = matrix_.outerIndexPtr()[2 * j] + 2 * (s - col_start_[j]);
}

int QuaternionMatrix::slot(int i, int j) const {
  const auto first = rows_.begin() + col_start_.at(j), last = rows_.begin() + col_start_.at(j + 1);
  const auto it = std::lower_bound(first, last, i);
  if (it == last || *it != i)
    throw std::out_of_range("quaternion matrix: block (" + std::to_string(i) + ", " +
                            std::to_string(j) + ") not in the pattern");
  return static_cast<int>(it - rows_.begin());
}

void QuaternionMatrix::set_zero() {
  std::fill(values_.begin(), values_.end(), Quaternion());
}

const ComplexSparse& QuaternionMatrix::complex() {
  std::complex<double>* v = matrix_.valuePtr();
  const int* outer = matrix_.outerIndexPtr();
  for (int j = 0; j < n_; ++j) {
    const int shift = outer[2 * j + 1] - outer[2 * j];  // column 2j + 1 starts this much later
    for (int s = col_start_[j]; s < col_start_[j + 1]; ++s) {
      const Quaternion& q = values_[s];
      const std::complex<double> p1(q.a, q.b), p2(q.c, q.d);
      const int p = pos_[s];
      v[p] = p1;
      v[p + 1] = std::conj(p2);
      v[p + shift] = -p2;
      v[p + shift + 1] = std::conj(p1);
    }
  }
  return matrix_;
}

}  // namespace bonnet
