#include "bb/sparse/kf_sparse.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/number_text.h"

namespace bb {
namespace {

using ColSparse = Eigen::SparseMatrix<double>;

void RequirePositive(const Vec& widths, const char* field) {
  for (Eigen::Index i = 0; i < widths.size(); ++i) {
    if (!(widths(i) > 0)) {
      throw InputError(fmt::format("estimator kf-sparse: {}", field),
                       fmt::format("entry {} is {}; the information form needs every half-width "
                                   "> 0 (it inverts the covariance)",
                                   i, widths(i)));
    }
  }
}

// The storage index of entry (row, col) of a compressed column-major matrix (the entry exists).
int StorageIndex(const ColSparse& m, Eigen::Index row, Eigen::Index col) {
  const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
  const int* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, static_cast<int>(row));
  if (it == end || *it != row) throw std::logic_error("kf-sparse: entry missing from the pattern");
  return static_cast<int>(it - m.innerIndexPtr());
}

// ||A||_1 ||A||_inf >= ||A||_2^2 (Hoelder): a bound that needs no eigensolver and is never
// below the true norm, which the conservative prior requires (a power iteration would be tighter
// but approaches the norm from below).
double SpectralNormSquaredBound(const SparseMat& a) {
  Vec row_sums = Vec::Zero(a.rows());
  Vec col_sums = Vec::Zero(a.cols());
  for (Eigen::Index i = 0; i < a.outerSize(); ++i) {
    for (SparseMat::InnerIterator it(a, i); it; ++it) {
      row_sums(i) += std::abs(it.value());
      col_sums(it.col()) += std::abs(it.value());
    }
  }
  return row_sums.maxCoeff() * col_sums.maxCoeff();
}

// 1 on every entry of m's pattern (so that a sum of patterns never cancels).
ColSparse PatternOf(const ColSparse& m) {
  ColSparse p = m;
  for (Eigen::Index k = 0; k < p.nonZeros(); ++k) p.valuePtr()[k] = 1;
  return p;
}

// Debian's CHOLMOD 3.0.14 runs parts of its supernodal factorisation in OpenMP regions with a
// compiled-in num_threads(4). The window matrices here (at most ~10^5 rows) are too small for that
// to pay, and on a 2-core machine shared with other work the extra threads mostly spin: a step at
// n = 1024, window 8, took 63 ms with them and 37 ms without. With max-active-levels 0 every
// OpenMP region runs on the thread that reaches it. It is process-wide, which is safe here:
// nothing else in beliefbench uses OpenMP (OpenBLAS is the pthread build and is already held to
// one thread by OPENBLAS_NUM_THREADS in scripts/setup.sh).
void RunOpenMpRegionsSerially() { omp_set_max_active_levels(0); }

}  // namespace

KfSparse::KfSparse(const SparseLinearModel& model, const KfSparseOptions& options)
    : SparseEstimator(model.state_dim(), model.input_dim(), model.obs_dim(), Guarantee::kConfidence,
                      options.confidence),
      n_(model.state_dim()),
      window_(options.window),
      chi2_(boost::math::quantile(boost::math::chi_squared(model.state_dim()), options.confidence)),
      probes_(options.probes),
      exact_trace_max_(options.exact_trace_max),
      seed_(options.seed),
      a_(model.A),
      b_(model.B),
      c_rows_(model.C) {
  if (window_ < 1) throw std::invalid_argument("KfSparse: window must be >= 1");
  RunOpenMpRegionsSerially();
  if (probes_ < 1) throw std::invalid_argument("KfSparse: probes must be >= 1");
  RequirePositive(model.process_half_widths, "process noise half-widths");
  RequirePositive(model.observation_half_widths, "observation noise half-widths");
  RequirePositive(model.initial_box.HalfWidths(), "initial box half-widths");
  a_.makeCompressed();
  b_.makeCompressed();
  c_rows_.makeCompressed();
  // Uniform in [-q, q]: variance q^2 / 3.
  q_inv_ = 3 * model.process_half_widths.cwiseAbs2().cwiseInverse();
  r_inv_ = 3 * model.observation_half_widths.cwiseAbs2().cwiseInverse();
  q_max_ = model.process_half_widths.cwiseAbs2().maxCoeff() / 3;
  a_norm2_ = SpectralNormSquaredBound(a_);

  const ColSparse a(a_);
  const ColSparse c(c_rows_);
  const ColSparse qi_a = q_inv_.asDiagonal() * a;
  const ColSparse at_qi_a = ColSparse(a.transpose()) * qi_a;
  const ColSparse ct_ri_c = ColSparse(c.transpose()) * (r_inv_.asDiagonal() * c);
  ColSparse identity(n_, n_);
  identity.setIdentity();
  const ColSparse pattern = PatternOf(identity) + PatternOf(at_qi_a) + PatternOf(ct_ri_c);
  diag_pattern_ = pattern.triangularView<Eigen::Lower>();
  diag_pattern_.makeCompressed();
  ata_values_ = Vec::Zero(diag_pattern_.nonZeros());
  ctc_values_ = Vec::Zero(diag_pattern_.nonZeros());
  diag_entries_.assign(static_cast<std::size_t>(n_), -1);
  for (Eigen::Index j = 0; j < diag_pattern_.outerSize(); ++j) {
    for (ColSparse::InnerIterator it(diag_pattern_, j); it; ++it) {
      const Eigen::Index e = &it.value() - diag_pattern_.valuePtr();
      ata_values_(e) = at_qi_a.coeff(it.row(), j);
      ctc_values_(e) = ct_ri_c.coeff(it.row(), j);
      if (it.row() == j) diag_entries_[static_cast<std::size_t>(j)] = static_cast<int>(e);
    }
  }
  off_diagonal_ = -qi_a;
  off_diagonal_.makeCompressed();

  windows_.resize(static_cast<std::size_t>(window_));
  y_.assign(static_cast<std::size_t>(window_), Vec::Zero(model.obs_dim()));
  u_.assign(static_cast<std::size_t>(window_), Vec::Zero(model.input_dim()));
  filtered_mean_.assign(static_cast<std::size_t>(window_), Vec::Zero(n_));
  observed_.assign(static_cast<std::size_t>(window_), 0);
  // Every window length's symbolic analysis up front, so that no step pays for one.
  for (int states = 1; states <= window_; ++states) WindowOf(states);
  Reset(model.initial_box);
}

KfSparse::~KfSparse() = default;

KfSparse::Window& KfSparse::WindowOf(int states) const {
  std::unique_ptr<Window>& slot = windows_[static_cast<std::size_t>(states - 1)];
  if (slot) return *slot;
  auto w = std::make_unique<Window>();
  const Eigen::Index size = static_cast<Eigen::Index>(states) * n_;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(states) *
                  static_cast<std::size_t>(diag_pattern_.nonZeros() + off_diagonal_.nonZeros()));
  for (int blk = 0; blk < states; ++blk) {
    const Eigen::Index offset = static_cast<Eigen::Index>(blk) * n_;
    for (Eigen::Index j = 0; j < diag_pattern_.outerSize(); ++j) {
      for (ColSparse::InnerIterator it(diag_pattern_, j); it; ++it) {
        entries.emplace_back(offset + it.row(), offset + j, 1.0);
      }
    }
    if (blk + 1 < states) {
      // Block (blk + 1, blk) = -Q^-1 A, below the diagonal; its values never change.
      for (Eigen::Index j = 0; j < off_diagonal_.outerSize(); ++j) {
        for (ColSparse::InnerIterator it(off_diagonal_, j); it; ++it) {
          entries.emplace_back(offset + n_ + it.row(), offset + j, it.value());
        }
      }
    }
  }
  w->matrix.resize(size, size);
  w->matrix.setFromTriplets(entries.begin(), entries.end());
  w->matrix.makeCompressed();
  w->block_positions.resize(static_cast<std::size_t>(states));
  for (int blk = 0; blk < states; ++blk) {
    const Eigen::Index offset = static_cast<Eigen::Index>(blk) * n_;
    std::vector<int>& positions = w->block_positions[static_cast<std::size_t>(blk)];
    positions.resize(static_cast<std::size_t>(diag_pattern_.nonZeros()));
    for (Eigen::Index j = 0; j < diag_pattern_.outerSize(); ++j) {
      for (ColSparse::InnerIterator it(diag_pattern_, j); it; ++it) {
        const Eigen::Index e = &it.value() - diag_pattern_.valuePtr();
        positions[static_cast<std::size_t>(e)] =
            StorageIndex(w->matrix, offset + it.row(), offset + j);
      }
    }
  }
  w->factor = std::make_unique<Factor>();
  w->factor->setMode(Eigen::CholmodAuto);
  w->factor->analyzePattern(w->matrix);
  if (w->factor->info() != Eigen::Success) {
    throw std::runtime_error("kf-sparse: CHOLMOD's symbolic analysis failed");
  }
  slot = std::move(w);
  return *slot;
}

void KfSparse::Assemble(Window& w, int states, bool last_has_successor) const {
  double* values = w.matrix.valuePtr();
  const Eigen::Index entries = diag_pattern_.nonZeros();
  for (int blk = 0; blk < states; ++blk) {
    const bool has_successor = blk + 1 < states || last_has_successor;
    const bool observed = observed_[static_cast<std::size_t>(Ring(blk))] != 0;
    const std::vector<int>& positions = w.block_positions[static_cast<std::size_t>(blk)];
    for (Eigen::Index e = 0; e < entries; ++e) {
      values[positions[static_cast<std::size_t>(e)]] =
          (has_successor ? ata_values_(e) : 0.0) + (observed ? ctc_values_(e) : 0.0);
    }
    // The oldest state's prior, every other state's transition from its predecessor.
    const Vec& diagonal = blk == 0 ? prior_info_ : q_inv_;
    for (int i = 0; i < n_; ++i) {
      values[positions[static_cast<std::size_t>(diag_entries_[static_cast<std::size_t>(i)])]] +=
          diagonal(i);
    }
  }
}

void KfSparse::DoReset(const Box& initial_box) {
  const Vec half = initial_box.HalfWidths();
  if (!(half.minCoeff() > 0)) {
    throw std::invalid_argument(
        "KfSparse::Reset: the initial box has a zero half-width (P_0^-1 is needed)");
  }
  states_ = 1;
  first_ = 0;
  prior_mean_ = initial_box.Center();
  prior_info_ = 3 * half.cwiseAbs2().cwiseInverse();
  prior_bound_ = half.cwiseAbs2().maxCoeff() / 3;
  std::fill(observed_.begin(), observed_.end(), 0);
  probe_rng_ = MakeRng(seed_, {StableHash("kf-sparse/probes")});
  solved_ = false;
}

StepStatus KfSparse::DoPredict(const VecRef& u) {
  Solve();  // the newest state's mean (filtered when an update came first) is needed below
  u_[static_cast<std::size_t>(Ring(states_ - 1))] = u;
  if (states_ < window_) {
    ++states_;
  } else {
    // Slide: x_s leaves, x_{s+1} gets the prior N(A mu_{s|s} + B u_s, s_{s+1} I).
    const auto oldest = static_cast<std::size_t>(Ring(0));
    prior_mean_ = a_ * filtered_mean_[oldest] + b_ * u_[oldest];
    prior_bound_ = a_norm2_ * prior_bound_ + q_max_;
    prior_info_.setConstant(1 / prior_bound_);
    first_ = (first_ + 1) % window_;
  }
  observed_[static_cast<std::size_t>(Ring(states_ - 1))] = 0;
  solved_ = false;
  return StepStatus::kOk;
}

StepStatus KfSparse::DoUpdate(const VecRef& y) {
  const auto newest = static_cast<std::size_t>(Ring(states_ - 1));
  y_[newest] = y;
  observed_[newest] = 1;
  solved_ = false;
  return Solve();
}

StepStatus KfSparse::DoUpdateMissing() {
  observed_[static_cast<std::size_t>(Ring(states_ - 1))] = 0;
  solved_ = false;
  return Solve();
}

StepStatus KfSparse::Solve() const {
  if (solved_) return solve_status_;
  const Eigen::Index size = static_cast<Eigen::Index>(states_) * n_;
  eta_.setZero(size);
  eta_.head(n_) = prior_info_.cwiseProduct(prior_mean_);
  for (int blk = 0; blk < states_; ++blk) {
    const auto slot = static_cast<std::size_t>(Ring(blk));
    const Eigen::Index offset = static_cast<Eigen::Index>(blk) * n_;
    if (blk + 1 < states_ && b_.cols() > 0) {
      // x_{k+1} = A x_k + B u_k + w: +Q^-1 B u on x_{k+1}, -A^T Q^-1 B u on x_k.
      const Vec drive = q_inv_.cwiseProduct(b_ * u_[slot]);
      eta_.segment(offset + n_, n_) += drive;
      eta_.segment(offset, n_) -= a_.transpose() * drive;
    }
    if (observed_[slot] != 0) {
      eta_.segment(offset, n_) += c_rows_.transpose() * r_inv_.cwiseProduct(y_[slot]);
    }
  }
  Window& w = WindowOf(states_);
  Assemble(w, states_, false);
  w.factor->factorize(w.matrix);
  solved_ = true;
  rest_factored_ = false;
  size_valid_ = false;
  if (w.factor->info() != Eigen::Success) {
    // Not positive definite in floating point: keep the previous mean (the step is reported).
    solve_status_ = StepStatus::kSolverFailed;
    return solve_status_;
  }
  joint_mean_ = w.factor->solve(eta_);
  mean_ = joint_mean_.tail(n_);
  filtered_mean_[static_cast<std::size_t>(Ring(states_ - 1))] = mean_;
  solve_status_ = StepStatus::kOk;
  return solve_status_;
}

const Vec& KfSparse::Center() const {
  Solve();
  return mean_;
}

double KfSparse::DoNormalisedDistance(const VecRef& x) const {
  Solve();
  const Vec delta = x - mean_;
  // delta^T Y_tt delta: the newest block is its transition (or the prior when it is the only
  // state) plus its observation; it has no successor.
  const Vec& diagonal = states_ == 1 ? prior_info_ : q_inv_;
  double quadratic = delta.cwiseAbs2().dot(diagonal);
  if (observed_[static_cast<std::size_t>(Ring(states_ - 1))] != 0) {
    quadratic += (c_rows_ * delta).cwiseAbs2().dot(r_inv_);
  }
  if (states_ > 1) {
    // Minus b^T Y_rr^-1 b with b = Y_rt delta = -A^T Q^-1 delta on the second-newest state.
    Window& rest = WindowOf(states_ - 1);
    if (!rest_factored_) {
      Assemble(rest, states_ - 1, true);
      rest.factor->factorize(rest.matrix);
      rest_factored_ = true;
    }
    if (rest.factor->info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
    Vec b = Vec::Zero(static_cast<Eigen::Index>(states_ - 1) * n_);
    b.tail(n_) = -(a_.transpose() * q_inv_.cwiseProduct(delta));
    const Vec z = rest.factor->solve(b);
    quadratic -= b.dot(z);
  }
  return std::sqrt(std::max(quadratic, 0.0) / chi2_);
}

Mat KfSparse::MarginalCovariance() const {
  Solve();
  const Eigen::Index size = static_cast<Eigen::Index>(states_) * n_;
  Mat unit = Mat::Zero(size, n_);
  unit.bottomRows(n_).setIdentity();
  const Mat columns = WindowOf(states_).factor->solve(unit);
  Mat sigma = columns.bottomRows(n_);
  return (sigma + sigma.transpose()) / 2;
}

double KfSparse::Size() const {
  Solve();
  if (size_valid_) return size_;
  double trace = 0;
  if (n_ <= exact_trace_max_) {
    trace = MarginalCovariance().trace();
  } else {
    // Hutchinson: E[z^T Sigma z] = tr Sigma for z with independent +-1 entries.
    const Eigen::Index size = static_cast<Eigen::Index>(states_) * n_;
    Mat probes = Mat::Zero(size, probes_);
    for (int k = 0; k < probes_; ++k) {
      for (int i = 0; i < n_; ++i) {
        probes(size - n_ + i, k) = Uniform(probe_rng_, 0.0, 1.0) < 0.5 ? -1.0 : 1.0;
      }
    }
    const Mat solved = WindowOf(states_).factor->solve(probes);
    for (int k = 0; k < probes_; ++k) {
      trace += probes.col(k).tail(n_).dot(solved.col(k).tail(n_));
    }
    trace /= probes_;
  }
  size_ = chi2_ * trace;
  size_valid_ = true;
  return size_;
}

void RegisterKfSparse(SparseRegistry& registry) {
  SparseEstimatorInfo info;
  info.name = "kf-sparse";
  info.description =
      "fixed-lag information smoother on CHOLMOD (window of the last L states, conservative "
      "diagonal prior when it slides); belief = chi-square ellipsoid of the newest state";
  info.guarantee = Guarantee::kConfidence;
  info.params = {
      ParamSpec::Int("window", 8, 1, 64, "states in the smoothing window (L)"),
      ParamSpec::Double("confidence", 0.99, 0.5, 0.999999,
                        "belief set = chi-square ellipsoid at this level"),
      ParamSpec::Int("probes", 16, 1, 1000,
                     "Hutchinson probes of the size figure when n > exact_trace_max"),
      ParamSpec::Int("exact_trace_max", 256, 0, 4096,
                     "largest n whose size figure is the exact trace (n solves)"),
      ParamSpec::Int("seed", 1, 0, static_cast<long long>(kMaxSeed), "seed of the probes"),
  };
  info.factory = [](const SparseLinearModel& model, const ParamValues& params) {
    KfSparseOptions options;
    options.window = static_cast<int>(params.GetInt("window"));
    options.confidence = params.GetDouble("confidence");
    options.probes = static_cast<int>(params.GetInt("probes"));
    options.exact_trace_max = static_cast<int>(params.GetInt("exact_trace_max"));
    options.seed = static_cast<std::uint64_t>(params.GetInt("seed"));
    return std::unique_ptr<SparseEstimator>(std::make_unique<KfSparse>(model, options));
  };
  registry.Add(std::move(info));
}

}  // namespace bb
