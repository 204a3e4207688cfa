// SolveJointStep (joint_ellipsoid_sdp.h): assemble the SDP of derivations.md §4 in either form,
// solve it with SDPA, and verify the answer in double precision before anyone may use it.
#include "joint_ellipsoid_sdp.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace bb {
namespace {

using sdp::kConstant;
using sdp::SdpProblem;
using sdp::SdpStatus;

// Relative round-off of the computed quantities (c_hat, C F, products with N, the eigenvalues of
// the re-assembled LMI): 1e-13 is ~450 ulps, room for the O(n) accumulated operations of n <= 64,
// the convention of core/intersection.h.
constexpr double kRoundoff = 1e-13;

// Relative rank threshold for null(Gamma): directions in which Gamma is below 1e-12 of its largest
// pivot count as null. Counting a near-null direction as null only enlarges the set of xi the LMI
// must cover (sound); the verification accounts for the part of the true xi outside range(N).
constexpr double kNullRankTol = 1e-12;

// The step in units of s, with the zero columns dropped and the S-procedure groups laid out.
struct ScaledStep {
  int n = 0;
  int p = 0;
  int d = 0;                                // 1 + number of kept columns (xi = [1; z; r; s])
  double scale = 0;                         // s
  Mat phi0;                                 // n x d: [0, F, G_w, 0] / s
  Mat gamma;                                // p x d: [C c_hat - y, C F, C G_w, G_v] / s
  std::vector<std::pair<int, int>> groups;  // [begin, end) of each constraint |xi_g|^2 <= 1
};

// Appends the nonzero columns of `state_part` (with `obs_part`, their image in the measurement) as
// xi coordinates: one group for all of them (a ball) or one group each (a box's segments).
void AppendColumns(const Mat& state_part, const Mat& obs_part, bool each_own_group,
                   ScaledStep& step, std::vector<std::pair<Vec, Vec>>& columns) {
  int begin = -1;
  for (Eigen::Index j = 0; j < state_part.cols(); ++j) {
    if (state_part.col(j).isZero(0.0) && obs_part.col(j).isZero(0.0)) continue;
    const int index = 1 + static_cast<int>(columns.size());
    columns.emplace_back(state_part.col(j), obs_part.col(j));
    if (each_own_group) {
      step.groups.emplace_back(index, index + 1);
    } else if (begin < 0) {
      begin = index;
    }
  }
  if (!each_own_group && begin >= 0) {
    step.groups.emplace_back(begin, 1 + static_cast<int>(columns.size()));
  }
}

ScaledStep Scale(const JointStepData& data) {
  ScaledStep step;
  step.n = static_cast<int>(data.predicted_center.size());
  step.p = static_cast<int>(data.y.size());
  step.scale = std::sqrt(data.state_factor.squaredNorm() + data.process_factor.squaredNorm());
  const double s = step.scale;
  if (s == 0) return step;  // a point prediction: SolveJointStep needs nothing else
  std::vector<std::pair<Vec, Vec>> columns;  // (state column, measurement column), unscaled
  AppendColumns(data.state_factor, data.obs_matrix * data.state_factor, false, step, columns);
  AppendColumns(data.process_factor, data.obs_matrix * data.process_factor, data.process_box, step,
                columns);
  AppendColumns(Mat::Zero(step.n, data.obs_factor.cols()), data.obs_factor, data.obs_box, step,
                columns);
  step.d = 1 + static_cast<int>(columns.size());
  step.phi0 = Mat::Zero(step.n, step.d);
  step.gamma = Mat::Zero(step.p, step.d);
  step.gamma.col(0) = (data.obs_matrix * data.predicted_center - data.y) / s;
  for (int j = 1; j < step.d; ++j) {
    step.phi0.col(j) = columns[j - 1].first / s;
    step.gamma.col(j) = columns[j - 1].second / s;
  }
  return step;
}

// The shape variables P(i, j), i <= j, come first, column by column: the index of P(i, j).
int ShapeIndex(int i, int j) {
  if (i > j) std::swap(i, j);
  return j * (j + 1) / 2 + i;
}

void AddShapeVariables(SdpProblem& problem, int block, int n) {
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      const int v = problem.AddVariable(fmt::format("P({},{})", i, j), i == j ? 1.0 : 0.0);
      problem.AddLmiEntry(block, v, i, j, 1.0);
    }
  }
}

Mat ShapeFrom(const Vec& x, int n) {
  Mat p(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) p(i, j) = p(j, i) = x(ShapeIndex(i, j));
  }
  return p;
}

// Multipliers tau_g >= 0 (one per group, consecutive), their LP rows, and their coefficients in
// the LMI (added by the caller's `coefficient`). Returns the index of the first.
template <typename Coefficient>
int AddMultipliers(SdpProblem& problem, const ScaledStep& step, Coefficient coefficient) {
  const int first = problem.num_variables();
  for (std::size_t g = 0; g < step.groups.size(); ++g) {
    const int v = problem.AddVariable(fmt::format("tau{}", g));
    const int row = problem.AddScalarConstraint();
    problem.AddScalarEntry(row, v, 1.0);
    coefficient(v, step.groups[g]);
  }
  return first;
}

// The diagonal of Pi = diag(1 - sum tau, tau_g I_g) for multipliers tau (one per group).
Vec PiDiagonal(const ScaledStep& step, const Vec& tau) {
  Vec pi = Vec::Zero(step.d);
  pi(0) = 1.0 - tau.sum();
  for (std::size_t g = 0; g < step.groups.size(); ++g) {
    for (int i = step.groups[g].first; i < step.groups[g].second; ++i) pi(i) = tau(g);
  }
  return pi;
}

double SmallestEigenvalue(const Mat& m) {
  Eigen::SelfAdjointEigenSolver<Mat> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

// What the verification derives from the re-assembled LMI M = [[P, Phi N], [., N^T Pi N]]:
// with eps = max(0, -lambda_min(M)) + kRoundoff |M|_F, M + eps I >= 0, so by the Schur
// complement |Phi N eta|^2_{(P + eps I)^-1} <= eta^T (N^T Pi N) eta + eps |eta|^2 for every eta.
// For a feasible xi (xi_0 = 1, |xi_g| <= 1, at most `num_groups` groups) |xi|^2 <= B = 1 +
// num_groups and xi^T Pi xi <= 1 + sum_g max(0, -tau_g). The true xi lies in null(Gamma) only up
// to round-off: xi = N eta + N_perp zeta with |zeta| <= zeta_max (see NullSpaceResidual), which
// changes the quadratic form by at most 2 |Pi| sqrt(B) zeta_max + |Pi| zeta_max^2 and adds
// Phi N_perp zeta, a vector of length <= |Phi N_perp|_F zeta_max =: e, to x+ - c+. Hence
//   x+ in E(c+, (1 + sigma) (P + eps I)) (+) Ball(e),
//   sigma = sum_g max(0, -tau_g) + eps B + 2 |Pi| sqrt(B) zeta_max + |Pi| zeta_max^2,
// and the minimum-trace bound of that sum (derivations.md §1) is the verified shape.
Mat VerifiedShape(const Mat& lmi, const Mat& shape, const Vec& tau, const Vec& pi, int num_groups,
                  double zeta_max, double offset_norm) {
  const int n = static_cast<int>(shape.rows());
  const double eps = std::max(0.0, -SmallestEigenvalue(lmi)) + kRoundoff * lmi.norm();
  const double b = 1.0 + num_groups;
  const double pi_norm = pi.cwiseAbs().maxCoeff();
  const double sigma = tau.cwiseMin(0.0).cwiseAbs().sum() + eps * b +
                       2.0 * pi_norm * std::sqrt(b) * zeta_max + pi_norm * zeta_max * zeta_max;
  Mat out = (1.0 + sigma) * (shape + eps * Mat::Identity(n, n));
  const double e = offset_norm * zeta_max;
  if (e > 0) {
    const double s1 = std::sqrt(out.trace());
    const double s2 = std::sqrt(static_cast<double>(n)) * e;
    out *= (s1 + s2) / s1;
    out.diagonal().array() += (s1 + s2) * e * e / s2;
  }
  return out;
}

struct Candidate {
  Mat shape;   // scaled P+ from the solver
  Vec center;  // c+ in model units
  Mat lmi;     // the LMI re-assembled from the solver's variables
  Vec tau;
  Vec pi;
  double zeta_max = 0;
  double offset_norm = 0;  // |Phi N_perp|_F
};

JointStepResult Finish(const ScaledStep& step, const sdp::SdpSolution& solution,
                       const Candidate& candidate, const JointSdpOptions& options) {
  JointStepResult result;
  result.solver = solution.status;
  result.iterations = solution.iterations;
  result.phase = solution.phase;
  const double s2 = step.scale * step.scale;
  result.solver_trace = s2 * candidate.shape.trace();
  if (!candidate.lmi.allFinite() || !candidate.center.allFinite()) return result;
  const Mat verified = VerifiedShape(candidate.lmi, candidate.shape, candidate.tau, candidate.pi,
                                     static_cast<int>(step.groups.size()), candidate.zeta_max,
                                     candidate.offset_norm);
  result.inflation = verified.trace() - candidate.shape.trace();  // in units of s^2
  result.verified = verified.allFinite() && result.inflation <= options.max_inflation;
  Mat shape = s2 * verified;
  Symmetrize(shape);
  result.set = Ellipsoid::Unchecked(candidate.center, std::move(shape));
  return result;
}

JointStepResult SolveNullSpace(const JointStepData& data, const ScaledStep& step,
                               const JointSdpOptions& options) {
  const int n = step.n;
  const int d = step.d;
  Eigen::ColPivHouseholderQR<Mat> qr(step.gamma.transpose());
  qr.setThreshold(kNullRankTol);
  const int rank = static_cast<int>(qr.rank());
  const int k = d - rank;
  JointStepResult failed;
  if (k == 0) {
    failed.phase = "null(Gamma) = {0}";
    return failed;
  }
  const Mat q = qr.householderQ();
  const Mat basis = q.rightCols(k);   // N
  const Mat perp = q.leftCols(rank);  // N_perp
  const Vec n0 = basis.row(0).transpose();
  const Mat phi0_n = step.phi0 * basis;

  SdpProblem problem;
  const int block = problem.AddLmi(n + k);
  AddShapeVariables(problem, block, n);
  const int first_delta = problem.num_variables();
  for (int i = 0; i < n; ++i) {
    const int v = problem.AddVariable(fmt::format("delta{}", i));
    // Phi's first column is c_hat - c+ = -s delta: Phi N gets -delta n0^T.
    for (int l = 0; l < k; ++l) problem.AddLmiEntry(block, v, i, n + l, -n0(l));
  }
  problem.AddLmiBlock(block, kConstant, 0, n, phi0_n);
  problem.AddLmiBlock(block, kConstant, n, n, n0 * n0.transpose());
  const int first_tau = AddMultipliers(problem, step, [&](int v, std::pair<int, int> group) {
    const auto rows = basis.middleRows(group.first, group.second - group.first);
    problem.AddLmiBlock(block, v, n, n, rows.transpose() * rows - n0 * n0.transpose());
  });

  const sdp::SdpSolution solution = sdp::SolveSdp(problem, options.solver);
  if (solution.status != SdpStatus::kOptimal) {
    failed.solver = solution.status;
    failed.iterations = solution.iterations;
    failed.phase = solution.phase;
    return failed;
  }
  Candidate candidate;
  candidate.shape = ShapeFrom(solution.x, n);
  const Vec delta = solution.x.segment(first_delta, n);
  candidate.tau = solution.x.segment(first_tau, static_cast<Eigen::Index>(step.groups.size()));
  candidate.center = data.predicted_center + step.scale * delta;
  candidate.pi = PiDiagonal(step, candidate.tau);
  Mat phi = step.phi0;
  phi.col(0) = -delta;
  candidate.lmi.resize(n + k, n + k);
  candidate.lmi.topLeftCorner(n, n) = candidate.shape;
  candidate.lmi.topRightCorner(n, k) = phi * basis;
  candidate.lmi.bottomLeftCorner(k, n) = candidate.lmi.topRightCorner(n, k).transpose();
  candidate.lmi.bottomRightCorner(k, k) = basis.transpose() * candidate.pi.asDiagonal() * basis;
  // The true xi solves the exact measurement equation; the computed Gamma differs from the exact
  // one by round-off (rho), and range(N) is null(Gamma) only up to |Gamma N|. With |Gamma N_perp
  // zeta| >= sigma_min(Gamma N_perp) |zeta|: |zeta| <= (rho + |Gamma N|_F sqrt(B)) / sigma_min.
  if (rank > 0) {
    const double b = 1.0 + static_cast<double>(step.groups.size());
    const double rho =
        kRoundoff *
        ((data.obs_matrix.norm() * data.predicted_center.norm() + data.y.norm()) / step.scale +
         step.gamma.norm() * std::sqrt(b));
    const double leak = (step.gamma * basis).norm();
    Eigen::JacobiSVD<Mat> svd(step.gamma * perp);
    const double sigma_min = svd.singularValues()(rank - 1);
    candidate.zeta_max = sigma_min > 0 ? (rho + leak * std::sqrt(b)) / sigma_min
                                       : std::numeric_limits<double>::infinity();
    candidate.offset_norm = (phi * perp).norm();
  }
  return Finish(step, solution, candidate, options);
}

JointStepResult SolveGain(const JointStepData& data, const ScaledStep& step,
                          const JointSdpOptions& options) {
  const int n = step.n;
  const int p = step.p;
  const int d = step.d;
  // Psi = Gamma without its first column: Phi(K) = Phi0 - K Psi (the first column of Phi is 0
  // because c+ = c_hat + K (y - C c_hat)).
  Mat psi = step.gamma;
  psi.col(0).setZero();

  SdpProblem problem;
  const int block = problem.AddLmi(n + d);
  AddShapeVariables(problem, block, n);
  const int first_gain = problem.num_variables();
  for (int j = 0; j < p; ++j) {
    for (int i = 0; i < n; ++i) {
      const int v = problem.AddVariable(fmt::format("K({},{})", i, j));
      for (int l = 0; l < d; ++l) problem.AddLmiEntry(block, v, i, n + l, -psi(j, l));
    }
  }
  problem.AddLmiBlock(block, kConstant, 0, n, step.phi0);
  problem.AddLmiEntry(block, kConstant, n, n, 1.0);
  const int first_tau = AddMultipliers(problem, step, [&](int v, std::pair<int, int> group) {
    problem.AddLmiEntry(block, v, n, n, -1.0);
    for (int i = group.first; i < group.second; ++i) {
      problem.AddLmiEntry(block, v, n + i, n + i, 1.0);
    }
  });

  const sdp::SdpSolution solution = sdp::SolveSdp(problem, options.solver);
  if (solution.status != SdpStatus::kOptimal) {
    JointStepResult failed;
    failed.solver = solution.status;
    failed.iterations = solution.iterations;
    failed.phase = solution.phase;
    return failed;
  }
  Candidate candidate;
  candidate.shape = ShapeFrom(solution.x, n);
  const Mat gain = solution.x.segment(first_gain, n * p).reshaped(n, p);
  candidate.tau = solution.x.segment(first_tau, static_cast<Eigen::Index>(step.groups.size()));
  candidate.center =
      data.predicted_center + gain * (data.y - data.obs_matrix * data.predicted_center);
  candidate.pi = PiDiagonal(step, candidate.tau);
  candidate.lmi.resize(n + d, n + d);
  candidate.lmi.topLeftCorner(n, n) = candidate.shape;
  candidate.lmi.topRightCorner(n, d) = step.phi0 - gain * psi;
  candidate.lmi.bottomLeftCorner(d, n) = candidate.lmi.topRightCorner(n, d).transpose();
  candidate.lmi.bottomRightCorner(d, d) = candidate.pi.asDiagonal();
  return Finish(step, solution, candidate, options);
}

}  // namespace

JointStepResult SolveJointStep(const JointStepData& data, const JointSdpOptions& options) {
  const ScaledStep step = Scale(data);
  if (step.scale == 0 && data.predicted_center.allFinite()) {
    // The predicted set is the point c_hat: nothing to optimise, and the point is exact.
    JointStepResult point;
    point.solver = SdpStatus::kOptimal;
    point.verified = true;
    point.phase = "point";
    point.set = Ellipsoid::Unchecked(data.predicted_center, Mat::Zero(step.n, step.n));
    return point;
  }
  if (!std::isfinite(step.scale) || !step.phi0.allFinite() || !step.gamma.allFinite()) {
    JointStepResult failed;
    failed.phase = "non-finite data";
    return failed;
  }
  return options.form == JointSdpForm::kNullSpace ? SolveNullSpace(data, step, options)
                                                  : SolveGain(data, step, options);
}

}  // namespace bb
