// A small linear semidefinite program over named scalar variables, and its solution by SDPA
// (Debian libsdpa-dev; Yamashita, Fujisawa and Kojima 2003). Only sdp_problem.cc knows SDPA's API.
//
//   minimise    sum_i cost_i x_i
//   subject to  G_b + sum_i x_i H_{b,i}  >= 0   (positive semidefinite) for every LMI block b,
//               g_l + sum_i x_i h_{l,i}  >= 0   for every scalar row l,
//
// with symmetric G_b, H_{b,i}. This is SDPA's primal form X = sum_i F_i x_i - F_0 (F_i = H_i,
// F_0 = -G): the LMI blocks are its SDP blocks, the scalar rows one LP block.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bb/core/linalg.h"

namespace bb::sdp {

// The variable index that stands for the constant term G (or g) of a block or row.
inline constexpr int kConstant = -1;

class SdpProblem {
 public:
  // Returns the variable's index (0, 1, ... in the order added). Names are for diagnostics and
  // FindVariable; they need not be unique (FindVariable returns the first).
  int AddVariable(std::string name, double cost = 0.0);
  // A size x size LMI block; returns its index. Throws std::invalid_argument unless size >= 1.
  int AddLmi(int size);
  // A scalar constraint g + sum_i x_i h_i >= 0; returns its index.
  int AddScalarConstraint();

  // Adds `value` to entry (i, j) and, by symmetry, (j, i) of the coefficient of `var` (kConstant:
  // the constant term) in LMI block `block`. Repeated calls accumulate. Throws
  // std::invalid_argument on an index out of range.
  void AddLmiEntry(int block, int var, int i, int j, double value);
  // Adds the symmetric part (m + m^T) / 2 of `m`, placed at rows/columns [row0, row0 + rows) x
  // [col0, col0 + cols) and mirrored, i.e. a rectangular off-diagonal block m contributes m at
  // (row0, col0) and m^T at (col0, row0); it must not overlap the diagonal. For a diagonal
  // placement (row0 == col0) m must be square and is symmetrised. Zero entries are skipped.
  void AddLmiBlock(int block, int var, int row0, int col0, const MatRef& m);
  // Adds `value` to the coefficient of `var` (kConstant: g) in scalar row `row`.
  void AddScalarEntry(int row, int var, double value);

  int num_variables() const { return static_cast<int>(names_.size()); }
  int num_lmis() const { return static_cast<int>(lmi_sizes_.size()); }
  int num_scalar_constraints() const { return num_rows_; }
  int lmi_size(int block) const { return lmi_sizes_.at(block); }
  const std::string& variable_name(int var) const { return names_.at(var); }
  double cost(int var) const { return costs_.at(var); }
  // The first variable with this name, or -1.
  int FindVariable(std::string_view name) const;

  // G_b + sum_i x_i H_{b,i} (dense, symmetric) and g_l + sum_i x_i h_{l,i} at x (num_variables()
  // entries): what a caller verifies a solution with, independently of the solver.
  Mat EvaluateLmi(int block, const VecRef& x) const;
  double EvaluateScalar(int row, const VecRef& x) const;
  double Objective(const VecRef& x) const;

  struct Entry {
    int block;  // LMI block, or -1 - row for a scalar row
    int var;    // kConstant or a variable index
    int i;      // upper triangle: i <= j
    int j;
    double value;
  };
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  void CheckVariable(int var) const;

  std::vector<std::string> names_;
  std::vector<double> costs_;
  std::vector<int> lmi_sizes_;
  int num_rows_ = 0;
  std::vector<Entry> entries_;
};

enum class SdpStatus {
  kOptimal,     // converged: primal and dual feasible, relative duality gap within the tolerance
  kInfeasible,  // the constraints admit no x (SDPA: dual unbounded or primal infeasible)
  kUnbounded,   // the objective is unbounded below
  kFailed,      // no verdict: iteration limit, numerical breakdown, or stalled
};

std::string_view ToString(SdpStatus status);

struct SdpOptions {
  // SDPA's iteration cap (its default is 100; interior-point methods need 10-40 on small LMIs).
  int max_iterations = 100;
  // SDPA's epsilonStar (relative duality gap) and epsilonDash (relative feasibility error).
  double tolerance = 1e-7;
};

struct SdpSolution {
  SdpStatus status = SdpStatus::kFailed;
  Vec x;  // num_variables() entries (eliminated variables are 0)
  double primal_objective = 0;
  double dual_objective = 0;
  int iterations = 0;
  std::string phase;  // SDPA's phase string ("pdOPT", "noINFO", ...), for diagnostics
};

// Solves `problem` with SDPA. Never throws for numerical outcomes (they are a status); throws
// std::invalid_argument for a problem without variables or constraints.
//
// Details: a variable with no coefficient anywhere is fixed at 0 when its cost is 0 (SDPA rejects
// empty coefficient matrices) and makes the problem kUnbounded otherwise. SDPA's phase string
// (the documented naming, in which the x-problem above is the primal) maps to the status as: pdOPT
// -> kOptimal; pdFEAS with |primal - dual| <= 10 tolerance max(1, |primal|)
// -> kOptimal (SDPA reports pdFEAS on some degenerate problems it has in fact solved; the caller
// verifies the answer anyway); dUNBD, pINF_dFEAS, pdINF -> kInfeasible; pUNBD, pFEAS_dINF ->
// kUnbounded; anything else -> kFailed. Solves are serialised by a process-wide mutex: SDPA
// keeps static state (timers, counters and the mutex/condition variable of its threaded Schur
// step), so two solves must not run at once; SDPA is told to use one thread (it still starts one
// worker thread per iteration). SDPA's diagnostic messages to std::cout are discarded during the
// solve (std::cout's buffer is swapped while the mutex is held; nothing else in beliefbench writes
// to std::cout while estimating). Allocates (SDPA sizes its own workspaces per problem).
SdpSolution SolveSdp(const SdpProblem& problem, const SdpOptions& options = {});

}  // namespace bb::sdp
