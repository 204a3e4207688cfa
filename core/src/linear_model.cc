#include "bb/core/linear_model.h"

#include <fmt/format.h>

#include "bb/core/error.h"

namespace bb {
namespace {

void CheckSize(const std::string& where, const char* field, const Mat& m, Eigen::Index rows,
               Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw InputError(fmt::format("{}: {}", where, field),
                     fmt::format("expected {} x {}, got {} x {}", rows, cols, m.rows(), m.cols()));
  }
  if (!m.allFinite()) throw InputError(fmt::format("{}: {}", where, field), "NaN or infinity");
}

}  // namespace

void LinearModel::Validate(const std::string& where) const {
  const Eigen::Index n = A.rows();
  if (n == 0) throw InputError(where + ": A", "state dimension is 0");
  CheckSize(where, "A", A, n, n);
  CheckSize(where, "B", B, n, B.cols());
  CheckSize(where, "C", C, C.rows(), n);
  if (C.rows() == 0) throw InputError(where + ": C", "observation dimension is 0");
  if (process_noise.dim() != n) {
    throw InputError(
        where + ": process_noise",
        fmt::format("dimension {} does not match the state dimension {}", process_noise.dim(), n));
  }
  if (observation_noise.dim() != C.rows()) {
    throw InputError(where + ": observation_noise",
                     fmt::format("dimension {} does not match the observation dimension {}",
                                 observation_noise.dim(), C.rows()));
  }
  if (initial_set.dim() != n) {
    throw InputError(
        where + ": initial_set",
        fmt::format("dimension {} does not match the state dimension {}", initial_set.dim(), n));
  }
}

}  // namespace bb
