// The linear UBB model of the high-dimensional track with sparse matrices and box bounds:
// x+ = A x + B u + w, y = C x + v, |w_i| <= q_i, |v_j| <= r_j, x_0 in an axis-aligned box.
//
// It sits in core beside LinearModel (not in sparse/) because two libraries build or read it:
// envs (the sparse-grid scenario, which also offers a dense LinearModel for small grids) and
// sparse/ (the estimators that never form a dense n x n matrix).
#pragma once

#include <Eigen/SparseCore>
#include <string>

#include "bb/core/box.h"
#include "bb/core/linalg.h"
#include "bb/core/linear_model.h"

namespace bb {

// Compressed rows: the predict step is a row-by-row product and the update walks the rows of C.
using SparseMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

struct SparseLinearModel {
  SparseMat A;                  // n x n
  SparseMat B;                  // n x m (m may be 0)
  SparseMat C;                  // p x n
  Vec process_half_widths;      // q, n entries >= 0
  Vec observation_half_widths;  // r, p entries >= 0
  Box initial_box;              // contains x_0, dimension n

  int state_dim() const { return static_cast<int>(A.rows()); }
  int input_dim() const { return static_cast<int>(B.cols()); }
  int obs_dim() const { return static_cast<int>(C.rows()); }

  // Throws InputError(where + ": <field>", ...) on a dimension mismatch, a non-finite entry or a
  // negative half-width.
  void Validate(const std::string& where = "model") const;

  // The same model with dense matrices, box noise bounds and the minimum-trace ellipsoid around
  // the initial box as the initial set (it contains the box, so a guaranteed dense estimator stays
  // guaranteed). n x n doubles: only for small n.
  LinearModel ToDense() const;
};

}  // namespace bb
