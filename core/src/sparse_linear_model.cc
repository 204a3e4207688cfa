#include "bb/core/sparse_linear_model.h"

#include <fmt/format.h>

#include "bb/core/ellipsoid.h"
#include "bb/core/error.h"
#include "bb/core/noise_bound.h"

namespace bb {
namespace {

void CheckSparse(const std::string& where, const char* field, const SparseMat& m, Eigen::Index rows,
                 Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw InputError(fmt::format("{}: {}", where, field),
                     fmt::format("expected {} x {}, got {} x {}", rows, cols, m.rows(), m.cols()));
  }
  for (Eigen::Index k = 0; k < m.nonZeros(); ++k) {
    if (!std::isfinite(m.valuePtr()[k])) {
      throw InputError(fmt::format("{}: {}", where, field), "NaN or infinity");
    }
  }
}

void CheckHalfWidths(const std::string& where, const char* field, const Vec& q, Eigen::Index size,
                     const char* dimension) {
  if (q.size() != size) {
    throw InputError(fmt::format("{}: {}", where, field),
                     fmt::format("{} entries, the {} is {}", q.size(), dimension, size));
  }
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!(std::isfinite(q(i)) && q(i) >= 0)) {
      throw InputError(fmt::format("{}: {}", where, field),
                       fmt::format("entry {} is {}; half-widths must be finite and >= 0", i, q(i)));
    }
  }
}

}  // namespace

void SparseLinearModel::Validate(const std::string& where) const {
  const Eigen::Index n = A.rows();
  if (n == 0) throw InputError(where + ": A", "state dimension is 0");
  CheckSparse(where, "A", A, n, n);
  CheckSparse(where, "B", B, n, B.cols());
  CheckSparse(where, "C", C, C.rows(), n);
  if (C.rows() == 0) throw InputError(where + ": C", "observation dimension is 0");
  CheckHalfWidths(where, "process_half_widths", process_half_widths, n, "state dimension");
  CheckHalfWidths(where, "observation_half_widths", observation_half_widths, C.rows(),
                  "observation dimension");
  if (initial_box.dim() != n) {
    throw InputError(
        where + ": initial_box",
        fmt::format("dimension {} does not match the state dimension {}", initial_box.dim(), n));
  }
}

LinearModel SparseLinearModel::ToDense() const {
  LinearModel dense;
  dense.A = Mat(A);
  dense.B = Mat(B);
  dense.C = Mat(C);
  dense.process_noise = NoiseBound::MakeBox(process_half_widths);
  dense.observation_noise = NoiseBound::MakeBox(observation_half_widths);
  dense.initial_set = initial_box.MinTraceEnclosingEllipsoid();
  return dense;
}

}  // namespace bb
