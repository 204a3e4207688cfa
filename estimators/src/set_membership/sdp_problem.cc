// SdpProblem bookkeeping and the SDPA call (sdp_problem.h).
#include "sdp_problem.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <sdpa_call.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <streambuf>
#include <tuple>

namespace bb::sdp {
namespace {

// A pdFEAS answer counts as converged when its relative duality gap is within this multiple of
// the requested tolerance: SDPA stops with pdFEAS instead of pdOPT on some degenerate problems
// (e.g. an LP with a unique vertex) after reaching the gap it was asked for.
constexpr double kFeasibleGapFactor = 10.0;

// One SDPA solve at a time in the process (see SolveSdp's comment).
std::mutex& SdpaMutex() {
  static std::mutex mutex;
  return mutex;
}

// SDPA's BLAS is OpenBLAS on Debian (the libblas.so.3 alternative), whose worker threads
// busy-wait (sched_yield) between calls: on the small blocks of beliefbench's SDPs (sizes below
// ~40) that multiplied the CPU time of a solve by 5-10 in a measurement on 2 cores, for no gain.
// So the first solve sets OpenBLAS to one thread, if OpenBLAS is the BLAS (looked up at run time:
// a no-op with the reference BLAS). Process-wide; SDPA is beliefbench's only BLAS user.
void UseOneBlasThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetThreads = void (*)(int);
    void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (symbol != nullptr) reinterpret_cast<SetThreads>(symbol)(1);
  });
}

// Discards everything written to it (SDPA's rMessage diagnostics go to std::cout).
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char* /*s*/, std::streamsize n) override { return n; }
};

class CoutSilencer {
 public:
  CoutSilencer() : saved_(std::cout.rdbuf(&null_)) {}
  ~CoutSilencer() { std::cout.rdbuf(saved_); }
  CoutSilencer(const CoutSilencer&) = delete;
  CoutSilencer& operator=(const CoutSilencer&) = delete;

 private:
  NullBuffer null_;
  std::streambuf* saved_;
};

// Entries sorted by (block, var, i, j) with duplicates summed and zeros dropped.
std::vector<SdpProblem::Entry> MergedEntries(const std::vector<SdpProblem::Entry>& entries) {
  std::vector<SdpProblem::Entry> sorted = entries;
  const auto key = [](const SdpProblem::Entry& e) { return std::tie(e.block, e.var, e.i, e.j); };
  std::sort(sorted.begin(), sorted.end(),
            [&](const auto& a, const auto& b) { return key(a) < key(b); });
  std::vector<SdpProblem::Entry> merged;
  for (const auto& e : sorted) {
    if (!merged.empty() && key(merged.back()) == key(e)) {
      merged.back().value += e.value;
    } else {
      merged.push_back(e);
    }
  }
  std::erase_if(merged, [](const SdpProblem::Entry& e) { return e.value == 0.0; });
  return merged;
}

// SDPA's phase, read from its phase string: getPhaseValue() returns the solver's internal naming,
// in which primal and dual are swapped (SDPA 7 reversed its primal-dual convention, see
// REVERSE_PRIMAL_DUAL in sdpa_tool.h), while the string follows the documented convention in
// which the x-problem is the primal.
SdpStatus StatusFromPhase(std::string_view phase, double primal, double dual, double tolerance) {
  if (phase == "pdOPT") return SdpStatus::kOptimal;
  if (phase == "pdFEAS") {
    return std::abs(primal - dual) <=
                   kFeasibleGapFactor * tolerance * std::max(1.0, std::abs(primal))
               ? SdpStatus::kOptimal
               : SdpStatus::kFailed;
  }
  if (phase == "dUNBD" || phase == "pINF_dFEAS" || phase == "pdINF") {
    return SdpStatus::kInfeasible;
  }
  if (phase == "pUNBD" || phase == "pFEAS_dINF") return SdpStatus::kUnbounded;
  return SdpStatus::kFailed;
}

}  // namespace

int SdpProblem::AddVariable(std::string name, double cost) {
  names_.push_back(std::move(name));
  costs_.push_back(cost);
  return num_variables() - 1;
}

int SdpProblem::AddLmi(int size) {
  if (size < 1) throw std::invalid_argument("SdpProblem::AddLmi: size must be >= 1");
  lmi_sizes_.push_back(size);
  return num_lmis() - 1;
}

int SdpProblem::AddScalarConstraint() { return num_rows_++; }

void SdpProblem::CheckVariable(int var) const {
  if (var != kConstant && (var < 0 || var >= num_variables())) {
    throw std::invalid_argument(fmt::format("SdpProblem: no variable {}", var));
  }
}

void SdpProblem::AddLmiEntry(int block, int var, int i, int j, double value) {
  CheckVariable(var);
  if (block < 0 || block >= num_lmis()) {
    throw std::invalid_argument(fmt::format("SdpProblem: no LMI block {}", block));
  }
  const int size = lmi_sizes_[block];
  if (i < 0 || j < 0 || i >= size || j >= size) {
    throw std::invalid_argument(fmt::format(
        "SdpProblem: entry ({}, {}) outside LMI block {} of size {}", i, j, block, size));
  }
  if (value == 0.0) return;
  entries_.push_back({block, var, std::min(i, j), std::max(i, j), value});
}

void SdpProblem::AddLmiBlock(int block, int var, int row0, int col0, const MatRef& m) {
  if (row0 == col0 && m.rows() != m.cols()) {
    throw std::invalid_argument("SdpProblem::AddLmiBlock: a diagonal block must be square");
  }
  const bool disjoint = row0 + m.rows() <= col0 || col0 + m.cols() <= row0;
  if (row0 != col0 && !disjoint) {
    throw std::invalid_argument(
        "SdpProblem::AddLmiBlock: an off-diagonal block must not overlap the diagonal");
  }
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      const int i = row0 + static_cast<int>(r);
      const int j = col0 + static_cast<int>(c);
      if (row0 == col0) {
        // Each unordered pair once, with the symmetric part of m.
        if (i > j) continue;
        const double value = i == j ? m(r, c) : 0.5 * (m(r, c) + m(c, r));
        AddLmiEntry(block, var, i, j, value);
      } else {
        AddLmiEntry(block, var, i, j, m(r, c));
      }
    }
  }
}

void SdpProblem::AddScalarEntry(int row, int var, double value) {
  CheckVariable(var);
  if (row < 0 || row >= num_rows_) {
    throw std::invalid_argument(fmt::format("SdpProblem: no scalar constraint {}", row));
  }
  if (value == 0.0) return;
  entries_.push_back({-1 - row, var, 0, 0, value});
}

int SdpProblem::FindVariable(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

Mat SdpProblem::EvaluateLmi(int block, const VecRef& x) const {
  const int size = lmi_sizes_.at(block);
  Mat out = Mat::Zero(size, size);
  for (const Entry& e : entries_) {
    if (e.block != block) continue;
    const double value = e.var == kConstant ? e.value : e.value * x(e.var);
    out(e.i, e.j) += value;
    if (e.i != e.j) out(e.j, e.i) += value;
  }
  return out;
}

double SdpProblem::EvaluateScalar(int row, const VecRef& x) const {
  double out = 0;
  for (const Entry& e : entries_) {
    if (e.block != -1 - row) continue;
    out += e.var == kConstant ? e.value : e.value * x(e.var);
  }
  return out;
}

double SdpProblem::Objective(const VecRef& x) const {
  double out = 0;
  for (int v = 0; v < num_variables(); ++v) out += costs_[v] * x(v);
  return out;
}

std::string_view ToString(SdpStatus status) {
  switch (status) {
    case SdpStatus::kOptimal:
      return "optimal";
    case SdpStatus::kInfeasible:
      return "infeasible";
    case SdpStatus::kUnbounded:
      return "unbounded";
    case SdpStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

SdpSolution SolveSdp(const SdpProblem& problem, const SdpOptions& options) {
  if (problem.num_variables() == 0) throw std::invalid_argument("SolveSdp: no variables");
  if (problem.num_lmis() == 0 && problem.num_scalar_constraints() == 0) {
    throw std::invalid_argument("SolveSdp: no constraints");
  }
  const std::vector<SdpProblem::Entry> entries = MergedEntries(problem.entries());

  // SDPA rejects a variable whose coefficient matrices are all empty: fix such variables at 0
  // (or report the problem unbounded when they carry a cost) and number the others 1..m.
  const int nv = problem.num_variables();
  std::vector<int> used(nv, 0);
  for (const auto& e : entries) {
    if (e.var != kConstant) used[e.var] = 1;
  }
  SdpSolution solution;
  solution.x = Vec::Zero(nv);
  std::vector<int> sdpa_index(nv, 0);
  int m = 0;
  for (int v = 0; v < nv; ++v) {
    if (used[v]) {
      sdpa_index[v] = ++m;
    } else if (problem.cost(v) != 0.0) {
      solution.status = SdpStatus::kUnbounded;
      solution.phase = "free variable with a cost";
      return solution;
    }
  }
  if (m == 0) {
    // Only constants: feasible iff each block is, which the caller checks by evaluation.
    solution.status = SdpStatus::kOptimal;
    solution.phase = "constant";
    return solution;
  }

  UseOneBlasThread();
  const std::lock_guard<std::mutex> lock(SdpaMutex());
  const CoutSilencer silence;
  SDPA sdpa;
  sdpa.setDisplay(nullptr);
  sdpa.setResultFile(nullptr);
  sdpa.setNumThreads(1);
  sdpa.setParameterType(SDPA::PARAMETER_DEFAULT);
  sdpa.setParameterMaxIteration(options.max_iterations);
  sdpa.setParameterEpsilonStar(options.tolerance);
  sdpa.setParameterEpsilonDash(options.tolerance);

  const int lp_rows = problem.num_scalar_constraints();
  const int num_blocks = problem.num_lmis() + (lp_rows > 0 ? 1 : 0);
  sdpa.inputConstraintNumber(m);
  sdpa.inputBlockNumber(num_blocks);
  for (int b = 0; b < problem.num_lmis(); ++b) {
    sdpa.inputBlockSize(b + 1, problem.lmi_size(b));
    sdpa.inputBlockType(b + 1, SDPA::SDP);
  }
  const int lp_block = problem.num_lmis() + 1;
  if (lp_rows > 0) {
    sdpa.inputBlockSize(lp_block, -lp_rows);
    sdpa.inputBlockType(lp_block, SDPA::LP);
  }
  sdpa.initializeUpperTriangleSpace();
  for (int v = 0; v < nv; ++v) {
    if (used[v]) sdpa.inputCVec(sdpa_index[v], problem.cost(v));
  }
  for (const auto& e : entries) {
    const int k = e.var == kConstant ? 0 : sdpa_index[e.var];
    // X = sum F_k x_k - F_0: the constant term enters as -G.
    const double value = e.var == kConstant ? -e.value : e.value;
    if (e.block >= 0) {
      sdpa.inputElement(k, e.block + 1, e.i + 1, e.j + 1, value);
    } else {
      const int row = -1 - e.block;
      sdpa.inputElement(k, lp_block, row + 1, row + 1, value);
    }
  }
  sdpa.initializeUpperTriangle();
  sdpa.initializeSolve();
  sdpa.solve();

  const double* x = sdpa.getResultXVec();
  for (int v = 0; v < nv; ++v) {
    if (used[v]) solution.x(v) = x[sdpa_index[v] - 1];
  }
  solution.primal_objective = sdpa.getPrimalObj();
  solution.dual_objective = sdpa.getDualObj();
  solution.iterations = sdpa.getIteration();
  char phase[64] = {};
  sdpa.getPhaseString(phase);
  solution.phase = phase;
  solution.phase.erase(solution.phase.find_last_not_of(' ') + 1);
  solution.status = StatusFromPhase(solution.phase, solution.primal_objective,
                                    solution.dual_objective, options.tolerance);
  if (!solution.x.allFinite()) solution.status = SdpStatus::kFailed;
  sdpa.terminate();
  return solution;
}

}  // namespace bb::sdp
