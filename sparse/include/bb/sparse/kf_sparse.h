// kf-sparse: a fixed-lag information smoother on CHOLMOD, the Gaussian estimator of the sparse
// track (docs/estimators/kf-sparse.md).
//
// The exact Kalman filter has no sparse form here: its prediction (A Y^-1 A^T + Q)^-1 fills the
// information matrix. Over a window of the last L states, though, the joint information of
// (x_{t-L+1}, ..., x_t) is block tridiagonal with sparse blocks (Q^-1, A^T Q^-1 A, C^T R^-1 C,
// -Q^-1 A) and a sparsity pattern that does not depend on the data: CHOLMOD's symbolic analysis
// (fill-reducing ordering, supernodes) is done once per window length, and a step is one numeric
// factorisation and solves. Q = diag(q^2 / 3), R = diag(r^2 / 3) and P_0 = diag(h_0^2 / 3) are the
// covariances of the uniform distributions on the boxes, as kf moment-matches them.
//
// When the window slides, the exact prior of its new oldest state would be dense; it is replaced
// by N(A mu_{s|s} + B u_s, s_{s+1} I), where mu_{s|s} is the mean this filter gave x_s when it was
// the newest state and s_k bounds the data-free covariance (s_0 = max P_0, s_{k+1} =
// ||A||_2^2 s_k + max Q, with ||A||_2 <= sqrt(||A||_1 ||A||_inf)): less information than the exact
// prior, so the window's covariance is an upper bound (in the Loewner order) on the error
// covariance of its own mean under the Gaussian model. Within the first L steps nothing is
// replaced and the filter is the exact Kalman filter.
//
// Belief: E(mu_t, chi2_n(confidence) Sigma_t), Sigma_t the marginal covariance of x_t in the
// window. Containment: the marginal information of x_t is the Schur complement S = Y_tt -
// Y_tr Y_rr^-1 Y_rt, so (x - mu)^T S (x - mu) takes one more factorisation, of the window without
// its newest state (a fixed pattern too). Size: chi2 tr(Sigma_t), exact (n solves) for
// n <= exact_trace_max, else Hutchinson's estimate with `probes` Rademacher vectors drawn from the
// estimator's seed. Queries after a Predict factor the predicted window on first use.
#pragma once

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <vector>

#include "bb/core/random.h"
#include "bb/core/sparse_linear_model.h"
#include "bb/sparse/sparse_estimator.h"
#include "bb/sparse/sparse_registry.h"

namespace bb {

struct KfSparseOptions {
  int window = 8;
  double confidence = 0.99;
  int probes = 16;            // Hutchinson probes when n > exact_trace_max
  int exact_trace_max = 256;  // exact tr(Sigma_t) up to this n
  std::uint64_t seed = 1;     // the probes' stream
};

class KfSparse final : public SparseEstimator {
 public:
  // Throws InputError when a half-width of q, r or the initial box is 0 (the information form
  // needs Q^-1, R^-1 and P_0^-1).
  KfSparse(const SparseLinearModel& model, const KfSparseOptions& options);
  ~KfSparse() override;

  double Size() const override;
  const Vec& Center() const override;
  // Sigma_t, n x n: n solves; for tests and small n.
  Mat MarginalCovariance() const;
  // The number of states in the window now (1 after Reset, at most `window`).
  int window_states() const { return states_; }
  bool allocation_free() const override { return false; }  // CHOLMOD allocates

 private:
  using ColSparse = Eigen::SparseMatrix<double>;
  using Factor = Eigen::CholmodDecomposition<ColSparse, Eigen::Lower>;
  // A window of k states: the lower triangle of the block tridiagonal pattern, where each
  // diagonal block's values sit (block_positions[b][e] is the storage index of entry e of
  // diag_pattern_ in block b), and CHOLMOD's symbolic analysis of it.
  struct Window {
    ColSparse matrix;
    std::vector<std::vector<int>> block_positions;
    std::unique_ptr<Factor> factor;
  };

  void DoReset(const Box& initial_box) override;
  StepStatus DoPredict(const VecRef& u) override;
  StepStatus DoUpdate(const VecRef& y) override;
  StepStatus DoUpdateMissing() override;
  double DoNormalisedDistance(const VecRef& x) const override;

  Window& WindowOf(int states) const;
  // Writes the diagonal blocks of a window of `states` states into w.matrix (the last one with the
  // A^T Q^-1 A term of a successor when last_has_successor: the window without its newest state).
  void Assemble(Window& w, int states, bool last_has_successor) const;
  // Factors the window and solves for the mean (once per step: later calls return at once).
  StepStatus Solve() const;
  // The slot (0 = oldest) of time index `slot` in the ring buffers.
  int Ring(int slot) const { return (first_ + slot) % window_; }

  int n_;
  int window_;
  double chi2_;
  int probes_;
  int exact_trace_max_;
  std::uint64_t seed_;
  SparseMat a_;
  SparseMat b_;
  SparseMat c_rows_;
  Vec q_inv_;       // diag Q^-1
  Vec r_inv_;       // diag R^-1
  double a_norm2_;  // ||A||_2^2 bound
  double q_max_;
  ColSparse diag_pattern_;         // lower triangle of pattern(I + A^T Q^-1 A + C^T R^-1 C)
  Vec ata_values_;                 // A^T Q^-1 A on diag_pattern_'s storage (0 off its own pattern)
  Vec ctc_values_;                 // C^T R^-1 C on the same storage
  std::vector<int> diag_entries_;  // storage index of (i, i) in diag_pattern_
  ColSparse off_diagonal_;         // -Q^-1 A: block (k + 1, k) of the window
  mutable std::vector<std::unique_ptr<Window>> windows_;  // by number of states - 1

  // Window state: `states_` states, the oldest at ring slot first_.
  int states_ = 0;
  int first_ = 0;
  Vec prior_mean_;          // of the oldest state
  Vec prior_info_;          // diagonal information of the oldest state's prior
  double prior_bound_ = 0;  // s_k for the oldest state's time
  std::vector<Vec> y_;      // per ring slot
  std::vector<char> observed_;
  std::vector<Vec> u_;  // u_ring: the input from that slot's state to the next
  mutable std::vector<Vec>
      filtered_mean_;  // per ring slot: the mean when that state was the newest

  // The solution of the current step (mutable: queries after a Predict solve on first use).
  mutable bool solved_ = false;
  mutable bool rest_factored_ = false;
  mutable StepStatus solve_status_ = StepStatus::kOk;
  mutable Vec eta_;
  mutable Vec joint_mean_;
  mutable Vec mean_;
  mutable bool size_valid_ = false;
  mutable double size_ = 0;
  mutable Rng probe_rng_;
};

// Adds "kf-sparse" (parameters window, confidence, probes, seed).
void RegisterKfSparse(SparseRegistry& registry);

}  // namespace bb
