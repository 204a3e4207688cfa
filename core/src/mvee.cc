// Minimum-volume enclosing ellipsoid (see mvee.h for the guarantees and the degenerate cases).
//
// Notation: in the whitened r-dimensional subspace the points are z_i, lifted to q_i = [z_i; 1];
// for weights u on the simplex, X(u) = sum_i u_i q_i q_i^T and M_i = q_i^T X^-1 q_i
// = 1 + (z_i - c_u)^T S_u^-1 (z_i - c_u). Khachiyan's step moves weight towards the point with
// the largest M_j, the Wolfe-Atwood away step moves it off the support point with the smallest
// M_k (Todd and Yildirim 2007, Algorithm 4.1); both have the closed-form line search
//   beta = (M - (r + 1)) / ((r + 1) (M - 1)),  u <- (1 - beta) u + beta e_index,
// and the rank-one (Sherman-Morrison) update of X^-1 and of every M_i costs O(m r).
#include "bb/core/mvee.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bb {
namespace {

// X^-1 and every M_i are recomputed from the weights after this many rank-one updates (and always
// before the stopping rule is accepted): each update loses ~eps cond(X) relative accuracy, and a
// refresh costs about as much as r + 1 iterations.
constexpr int kRefreshPeriod = 32;

// An away step that (nearly) empties the design (1 + beta (M_k - 1) below this) would make X
// singular; it is replaced by a Khachiyan step. 1e-8 keeps cond(X) growth per step bounded by 1e8.
constexpr double kMinAwayDenominator = 1e-8;

// Products of a small matrix with many columns, written out: Eigen's GEMM and row-major GEMV
// kernels pack and zero-fill their operands on every call, which costs more than the arithmetic
// when the inner dimension is at most n + 1 and there are thousands of columns (measured: 3-10x
// slower here).

// out.col(i) = a * in.col(i), as a sum of columns of a (contiguous, vectorisable).
void MultiplyColumns(const MatRef& a, const MatRef& in, Eigen::Ref<Mat> out) {
  const Eigen::Index rows = a.rows();
  const Eigen::Index inner = a.cols();
  for (Eigen::Index i = 0; i < in.cols(); ++i) {
    double* o = &out(0, i);
    for (Eigen::Index k = 0; k < rows; ++k) o[k] = 0;
    for (Eigen::Index j = 0; j < inner; ++j) {
      const double coef = in(j, i);
      const double* col = a.col(j).data();
      for (Eigen::Index k = 0; k < rows; ++k) o[k] += coef * col[k];
    }
  }
}

// out(i) = |L in.col(i)|^2 for a lower-triangular L (row by row, no stores in the inner loop).
void LowerProductSquaredNorms(const MatRef& l, const MatRef& in, Eigen::Ref<Vec> out) {
  const Eigen::Index k = l.rows();
  const Eigen::Index ld = l.outerStride();
  const double* lp = l.data();
  for (Eigen::Index i = 0; i < in.cols(); ++i) {
    const double* x = in.col(i).data();
    double sum = 0;
    for (Eigen::Index r = 0; r < k; ++r) {
      double t = 0;
      for (Eigen::Index j = 0; j <= r; ++j) t += lp[j * ld + r] * x[j];
      sum += t * t;
    }
    out(i) = sum;
  }
}

// out(i) = a.col(i) . v.
void ColumnDots(const MatRef& a, const VecRef& v, Eigen::Ref<Vec> out) {
  const Eigen::Index rows = a.rows();
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const double* col = a.col(i).data();
    double sum = 0;
    for (Eigen::Index k = 0; k < rows; ++k) sum += col[k] * v(k);
    out(i) = sum;
  }
}

}  // namespace

MveeSolver::MveeSolver(int dim, int max_points)
    : n_(dim), max_m_(max_points), scatter_eigen_(std::max(dim, 0)) {
  if (dim < 1 || max_points < 1) {
    throw std::invalid_argument(
        fmt::format("MveeSolver: dim {} and max_points {} must be >= 1", dim, max_points));
  }
  reference_.resize(n_);
  mean_.resize(n_);
  centered_.resize(n_, max_m_);
  scatter_.resize(n_, n_);
  to_white_.resize(n_, n_);
  from_white_.resize(n_, n_);
  flat_.resize(n_, n_);
  lifted_.resize(n_ + 1, max_m_);
  work_.resize(n_ + 1, max_m_);
  weights_.resize(max_m_);
  lifted_norms_.resize(max_m_);
  products_.resize(max_m_);
  design_.resize(n_ + 1, n_ + 1);
  design_inv_.resize(n_ + 1, n_ + 1);
  g_.resize(n_ + 1);
  basis_.resize(n_, n_);
  direction_.resize(n_);
  center_white_.resize(n_);
  shape_white_.resize(n_, n_);
  small_.resize(n_, n_);
  shape_.resize(n_, n_);
  inv_factor_.resize(n_, n_);
  inv_factor_lifted_.resize(n_ + 1, n_ + 1);
  center_.resize(n_);
}

MveeReport MveeSolver::Compute(const MatRef& points, const MveeOptions& options, Ellipsoid* out) {
  const Eigen::Index m = points.cols();
  if (points.rows() != n_ || m < 1 || m > max_m_) {
    throw std::invalid_argument(
        fmt::format("MveeSolver::Compute: points are {} x {}, expected {} x [1, {}]", points.rows(),
                    m, n_, max_m_));
  }
  if (!points.allFinite()) throw std::invalid_argument("MveeSolver::Compute: points not finite");
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance) || options.max_iterations < 0) {
    throw std::invalid_argument(
        fmt::format("MveeSolver::Compute: tolerance {} must be > 0 and max_iterations {} >= 0",
                    options.tolerance, options.max_iterations));
  }
  if (out == nullptr) throw std::invalid_argument("MveeSolver::Compute: null output");
  if (out->dim() != n_) *out = Ellipsoid(n_);
  const int mi = static_cast<int>(m);
  MveeReport report;

  // Centre on differences from the first point, then on their mean.
  reference_ = points.col(0);
  auto y = centered_.leftCols(m);
  y = points.colwise() - reference_;
  mean_ = y.rowwise().sum() / static_cast<double>(m);
  y.colwise() -= mean_;
  scatter_.noalias() = y * y.transpose();
  scatter_ /= static_cast<double>(m);
  // The principal axes; should the QR iteration not converge (finite input has never been seen to
  // do so), the enclosing ball below is still a valid, if not minimal, answer.
  const bool decomposed = scatter_eigen_.Compute(scatter_);
  const Vec& variances = scatter_eigen_.eigenvalues();
  const Mat& axes = scatter_eigen_.eigenvectors();
  const double l_max = decomposed ? variances.maxCoeff() : 0.0;
  if (!(l_max > 0)) {
    EnclosingBall(points, out, &report);
    return report;
  }

  // Active (spread) and flat principal axes.
  const double flat_cut = kMveeFlatRatio * kMveeFlatRatio * l_max;
  int r = 0;
  int flat = 0;
  for (int k = 0; k < n_; ++k) {
    const double l = variances(k);
    if (l > flat_cut) {
      const double spread = std::sqrt(l);
      to_white_.row(r) = axes.col(k).transpose() / spread;
      from_white_.col(r) = axes.col(k) * spread;
      ++r;
    } else {
      flat_.col(flat++) = axes.col(k);
    }
  }
  report.rank = r;

  auto q = lifted_.topLeftCorner(r + 1, m);
  MultiplyColumns(to_white_.topRows(r), y, q.topRows(r));
  q.row(r).setOnes();
  report.converged = IterateKhachiyan(r, mi, options, &report);

  // The design's centre and covariance in whitened coordinates: E(c_u, r S_u) is the iterate.
  auto u = weights_.head(m);
  auto cz = center_white_.head(r);
  cz.noalias() = q.topRows(r) * u;
  auto sz = shape_white_.topLeftCorner(r, r);
  sz.setZero();
  auto dz = direction_.head(r);
  for (int i = 0; i < mi; ++i) {
    if (u(i) <= 0) continue;
    dz = q.col(i).head(r) - cz;
    sz.selfadjointView<Eigen::Lower>().rankUpdate(dz, u(i));
  }
  sz.triangularView<Eigen::StrictlyUpper>() = sz.transpose();

  // Back to the original coordinates, with the flat directions as in mvee.h.
  const double alpha = static_cast<double>(r) / n_;
  sz *= static_cast<double>(r) / alpha;
  auto tmp = small_.leftCols(r);
  tmp.noalias() = from_white_.leftCols(r) * sz;
  shape_.noalias() = tmp * from_white_.leftCols(r).transpose();
  if (flat > 0) {
    auto e = work_.topLeftCorner(flat, m);
    e.noalias() = flat_.leftCols(flat).transpose() * y;
    const double deviation = std::sqrt(e.colwise().squaredNorm().maxCoeff());
    const double rho = std::max(deviation, kMveeFlatRatio * std::sqrt(l_max));
    shape_.noalias() +=
        (rho * rho / (1 - alpha)) * flat_.leftCols(flat) * flat_.leftCols(flat).transpose();
  }
  Symmetrize(shape_);
  center_ = reference_ + mean_;
  center_.noalias() += from_white_.leftCols(r) * cz;

  // Exact containment scaling on the stored shape: s = max_i |L^-1 (x_i - c)|^2, P = L L^T. The
  // offsets are formed as x_i - c, as the containment check forms them (containment.cc).
  small_ = shape_;
  Eigen::LLT<Eigen::Ref<Mat>> llt(small_);
  if (llt.info() != Eigen::Success) {
    EnclosingBall(points, out, &report);
    return report;
  }
  inv_factor_.setIdentity();
  llt.matrixL().solveInPlace(inv_factor_);
  y = points.colwise() - center_;
  auto d = products_.head(m);
  LowerProductSquaredNorms(inv_factor_, y, d);
  const double s = d.maxCoeff();
  const double factor = s * (1 + kMveeScaleSlack);
  report.scale = s;
  report.volume_ratio_bound =
      r == n_ ? std::pow(factor, 0.5 * n_) : std::numeric_limits<double>::infinity();
  out->mutable_center() = center_;
  out->mutable_shape() = factor * shape_;
  return report;
}

void MveeSolver::EnclosingBall(const MatRef& points, Ellipsoid* out, MveeReport* report) {
  // All points coincide up to round-off (zero scatter) or the shape could not be factored: the
  // smallest ball about the centroid encloses them (the zero shape when they are identical).
  const Eigen::Index m = points.cols();
  center_ = reference_ + mean_;
  auto y = centered_.leftCols(m);
  y = points.colwise() - center_;
  const double radius_sq = y.colwise().squaredNorm().maxCoeff() * (1 + kMveeScaleSlack);
  out->mutable_center() = center_;
  out->mutable_shape().setIdentity();
  out->mutable_shape() *= radius_sq;
  report->rank = 0;
  report->converged = true;
  report->scale = radius_sq;
  report->volume_ratio_bound = std::numeric_limits<double>::infinity();
}

void MveeSolver::InitializeKumarYildirim(int r, int m) {
  // Kumar and Yildirim (2005): for r directions, each orthogonal to the differences chosen so far,
  // take the two extreme points. In whitened coordinates every direction has unit variance, so
  // each new difference has a nonzero component off the previous ones and the 2r points span the
  // subspace affinely: X(u) is nonsingular from the start.
  auto z = lifted_.topLeftCorner(r, m);
  auto u = weights_.head(m);
  u.setZero();
  auto proj = products_.head(m);
  for (int t = 0; t < r; ++t) {
    // The coordinate axis with the largest part orthogonal to the basis (pivoting keeps the
    // direction well away from the span already covered).
    double best = -1;
    for (int a = 0; a < r; ++a) {
      double residual_sq = 1;
      for (int k = 0; k < t; ++k) residual_sq -= basis_(a, k) * basis_(a, k);
      if (residual_sq > best) {
        best = residual_sq;
        // e_a - B_t B_t^T e_a, written out (a product with a strided row would allocate).
        for (int i = 0; i < r; ++i) {
          double sum = i == a ? 1.0 : 0.0;
          for (int k = 0; k < t; ++k) sum -= basis_(i, k) * basis_(a, k);
          direction_(i) = sum;
        }
      }
    }
    direction_.head(r).normalize();
    ColumnDots(z, direction_.head(r), proj);
    Eigen::Index hi = 0;
    Eigen::Index lo = 0;
    proj.maxCoeff(&hi);
    proj.minCoeff(&lo);
    u(hi) += 0.5 / r;
    u(lo) += 0.5 / r;
    auto b = basis_.col(t).head(r);
    b = z.col(hi) - z.col(lo);
    for (int pass = 0; pass < 2; ++pass) {  // Gram-Schmidt, twice for orthogonality to ~eps
      for (int k = 0; k < t; ++k) b -= basis_.col(k).head(r).dot(b) * basis_.col(k).head(r);
    }
    b.normalize();
  }
}

bool MveeSolver::ComputeDesignInverse(int r, int active) {
  // Columns at and beyond `active` carry zero weight, so X only needs the active ones.
  auto q = lifted_.topLeftCorner(r + 1, active);
  auto x = design_.topLeftCorner(r + 1, r + 1);
  x.setZero();
  for (int i = 0; i < active; ++i) {
    if (weights_(i) > 0) x.selfadjointView<Eigen::Lower>().rankUpdate(q.col(i), weights_(i));
  }
  x.triangularView<Eigen::StrictlyUpper>() = x.transpose();
  // X = L L^T: X^-1 = L^-T L^-1 and M_i = |L^-1 q_i|^2.
  Eigen::Ref<Mat> xr(x);
  Eigen::LLT<Eigen::Ref<Mat>> llt(xr);
  if (llt.info() != Eigen::Success) return false;
  auto l_inv = inv_factor_lifted_.topLeftCorner(r + 1, r + 1);
  l_inv.setIdentity();
  llt.matrixL().solveInPlace(l_inv);
  auto x_inv = design_inv_.topLeftCorner(r + 1, r + 1);
  x_inv.noalias() = l_inv.transpose() * l_inv;
  LowerProductSquaredNorms(l_inv, q, lifted_norms_.head(active));
  return true;
}

void MveeSolver::RefreshDesign(int r, int active) {
  // Drift or a near-singular design after many away steps: restart from uniform weights rather
  // than iterate on a broken inverse (in whitened coordinates uniform weights give X = [I 0; 0 1]).
  if (!ComputeDesignInverse(r, active)) {
    weights_.setZero();
    weights_.head(active).setConstant(1.0 / active);
    ComputeDesignInverse(r, active);
  }
}

void MveeSolver::SwapPoints(int r, int i, int j) {
  lifted_.col(i).head(r + 1).swap(lifted_.col(j).head(r + 1));
  std::swap(weights_(i), weights_(j));
  std::swap(lifted_norms_(i), lifted_norms_(j));
}

int MveeSolver::EliminatePoints(int r, int active, double m_max) {
  // Harman and Pronzato (2007): with eps = max_i M_i / h - 1 over all points (h = r + 1), a point
  // with M_i < h (1 + eps / 2 - sqrt(eps (4 + eps - 4 / h)) / 2) supports no optimal design. Only
  // zero-weight points are moved out (behind `active`), so the design is unchanged; the stopping
  // rule is checked over every point again, so the rule only saves work and never decides the
  // result.
  const double h = r + 1.0;
  const double eps = std::max(0.0, m_max / h - 1);
  const double cut = h * (1 + eps / 2 - std::sqrt(eps * (4 + eps - 4 / h)) / 2);
  for (int i = 0; i < active;) {
    if (weights_(i) == 0 && lifted_norms_(i) < cut) {
      SwapPoints(r, i, --active);
    } else {
      ++i;
    }
  }
  return active;
}

void MveeSolver::ApplyStep(int r, int active, int index, double beta) {
  auto q = lifted_.topLeftCorner(r + 1, active);
  auto x_inv = design_inv_.topLeftCorner(r + 1, r + 1);
  auto g = g_.head(r + 1);
  g.noalias() = x_inv * q.col(index);
  auto w = products_.head(active);
  ColumnDots(q, g, w);
  // X+ = (1 - beta) X + beta q q^T, so X+^-1 = (X^-1 - c g g^T) / (1 - beta) with
  // c = beta / (1 - beta + beta M_index), and M_i+ = (M_i - c (q_i^T g)^2) / (1 - beta).
  const double c = beta / (1 - beta + beta * lifted_norms_(index));
  const double inv = 1 / (1 - beta);
  x_inv.noalias() -= c * g * g.transpose();
  x_inv *= inv;
  auto mv = lifted_norms_.head(active);
  mv = (mv - c * w.cwiseAbs2()) * inv;
  weights_.head(active) *= 1 - beta;
  weights_(index) += beta;
}

bool MveeSolver::IterateKhachiyan(int r, int m, const MveeOptions& options, MveeReport* report) {
  InitializeKumarYildirim(r, m);
  int active = m;
  RefreshDesign(r, active);
  const double lifted_dim = r + 1.0;
  const double stop = 1 + (1 + options.tolerance) * r;  // M_i <= 1 + (1 + tol) r for every i
  int since_refresh = 0;
  bool fresh_eliminate = true;  // eliminate after the first exact evaluation
  int steps = 0;
  for (;;) {
    int up = 0;
    int down = -1;
    double m_up = -std::numeric_limits<double>::infinity();
    double m_down = std::numeric_limits<double>::infinity();
    for (int i = 0; i < active; ++i) {
      const double value = lifted_norms_(i);
      if (value > m_up) {
        m_up = value;
        up = i;
      }
      if (weights_(i) > 0 && value < m_down) {
        m_down = value;
        down = i;
      }
    }
    if (m_up <= stop) {
      if (since_refresh == 0 && active == m) {
        report->iterations = steps;
        return true;
      }
      // Accept the stopping rule only on exact values over every point (eliminated ones too).
      active = m;
      RefreshDesign(r, active);
      since_refresh = 0;
      fresh_eliminate = true;
      continue;
    }
    if (fresh_eliminate) {
      // Only on exact values over every point, where eps is the true maximum and the rule is
      // valid: eliminated points support no optimal design.
      active = EliminatePoints(r, active, m_up);
      fresh_eliminate = false;
      continue;
    }
    if (steps >= options.max_iterations) {
      report->iterations = steps;
      return false;
    }
    ++steps;
    const double gain_up = m_up - lifted_dim;
    const double gain_down = down >= 0 ? lifted_dim - m_down : -1;
    bool stepped = false;
    if (gain_down > gain_up && weights_(down) < 1) {
      const double drop = -weights_(down) / (1 - weights_(down));
      const double excess = m_down - 1;
      double beta = excess > 0 ? (m_down - lifted_dim) / (lifted_dim * excess) : drop;
      const bool dropped = beta <= drop;
      if (dropped) beta = drop;
      if (1 + beta * excess > kMinAwayDenominator) {
        ApplyStep(r, active, down, beta);
        if (dropped) weights_(down) = 0;
        stepped = true;
      }
    }
    if (!stepped) ApplyStep(r, active, up, gain_up / (lifted_dim * (m_up - 1)));
    if (++since_refresh >= kRefreshPeriod) {
      // Exact values over every point, then a valid elimination pass (O(m r^2) per
      // kRefreshPeriod steps, against O(active r) per step).
      active = m;
      RefreshDesign(r, active);
      since_refresh = 0;
      fresh_eliminate = true;
    }
  }
}

Ellipsoid MinVolumeEnclosingEllipsoid(const MatRef& points, const MveeOptions& options,
                                      MveeReport* report) {
  MveeSolver solver(static_cast<int>(points.rows()), std::max(1, static_cast<int>(points.cols())));
  Ellipsoid out(static_cast<int>(points.rows()));
  const MveeReport r = solver.Compute(points, options, &out);
  if (report != nullptr) *report = r;
  return out;
}

}  // namespace bb
