// The SDP layer (estimators/src/set_membership/sdp_problem.h) on problems with known answers:
// optimal, infeasible, unbounded, an iteration limit, variables without coefficients, and the
// assembly helpers that the verification relies on.
#include "set_membership/sdp_problem.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace bb::sdp {
namespace {

// SDPA stops at a relative duality gap of 1e-7 (the default tolerance); the optimal x of these
// well-conditioned problems is then accurate to ~1e-6.
constexpr double kSolutionTol = 1e-5;

// minimise x1 + x2 subject to [[x1, 1], [1, x2]] >= 0: x1 x2 >= 1, optimum x1 = x2 = 1.
TEST(SdpProblem, SolvesA2x2Lmi) {
  SdpProblem problem;
  const int x1 = problem.AddVariable("x1", 1.0);
  const int x2 = problem.AddVariable("x2", 1.0);
  const int block = problem.AddLmi(2);
  problem.AddLmiEntry(block, x1, 0, 0, 1.0);
  problem.AddLmiEntry(block, x2, 1, 1, 1.0);
  problem.AddLmiEntry(block, kConstant, 1, 0, 1.0);  // mirrored to (0, 1)
  const SdpSolution solution = SolveSdp(problem);
  ASSERT_EQ(solution.status, SdpStatus::kOptimal) << solution.phase;
  EXPECT_NEAR(solution.x(x1), 1.0, kSolutionTol);
  EXPECT_NEAR(solution.x(x2), 1.0, kSolutionTol);
  EXPECT_NEAR(solution.primal_objective, 2.0, kSolutionTol);
  EXPECT_GT(solution.iterations, 0);
  EXPECT_EQ(problem.FindVariable("x2"), x2);
  EXPECT_EQ(problem.FindVariable("x3"), -1);
}

// max t s.t. [[1, t], [t, 1]] >= 0 and t <= 0.5 (scalar row): t = 0.5, mixing both block kinds.
TEST(SdpProblem, MixesLmiBlocksAndScalarRows) {
  SdpProblem problem;
  const int t = problem.AddVariable("t", -1.0);
  const int block = problem.AddLmi(2);
  problem.AddLmiBlock(block, kConstant, 0, 0, Mat::Identity(2, 2));
  problem.AddLmiEntry(block, t, 0, 1, 1.0);
  const int row = problem.AddScalarConstraint();
  problem.AddScalarEntry(row, kConstant, 0.5);
  problem.AddScalarEntry(row, t, -1.0);
  const SdpSolution solution = SolveSdp(problem);
  ASSERT_EQ(solution.status, SdpStatus::kOptimal) << solution.phase;
  EXPECT_NEAR(solution.x(t), 0.5, kSolutionTol);
}

TEST(SdpProblem, ReportsInfeasibleAndUnbounded) {
  {
    // x >= 1 and x <= 0.
    SdpProblem problem;
    const int x = problem.AddVariable("x", 1.0);
    const int a = problem.AddScalarConstraint();
    problem.AddScalarEntry(a, x, 1.0);
    problem.AddScalarEntry(a, kConstant, -1.0);
    const int b = problem.AddScalarConstraint();
    problem.AddScalarEntry(b, x, -1.0);
    EXPECT_EQ(SolveSdp(problem).status, SdpStatus::kInfeasible);
  }
  {
    // minimise x subject to x <= 1.
    SdpProblem problem;
    const int x = problem.AddVariable("x", 1.0);
    const int a = problem.AddScalarConstraint();
    problem.AddScalarEntry(a, x, -1.0);
    problem.AddScalarEntry(a, kConstant, 1.0);
    EXPECT_EQ(SolveSdp(problem).status, SdpStatus::kUnbounded);
  }
}

TEST(SdpProblem, IterationLimitIsAFailure) {
  SdpProblem problem;
  const int x1 = problem.AddVariable("x1", 1.0);
  const int x2 = problem.AddVariable("x2", 1.0);
  const int block = problem.AddLmi(2);
  problem.AddLmiEntry(block, x1, 0, 0, 1.0);
  problem.AddLmiEntry(block, x2, 1, 1, 1.0);
  problem.AddLmiEntry(block, kConstant, 0, 1, 1.0);
  const SdpSolution solution = SolveSdp(problem, {.max_iterations = 1});
  EXPECT_EQ(solution.status, SdpStatus::kFailed) << solution.phase;
  EXPECT_LE(solution.iterations, 1);
}

// SDPA rejects empty coefficient matrices (it exits the process): the layer fixes a free
// variable without a cost at 0 and reports one with a cost as unbounded.
TEST(SdpProblem, VariablesWithoutCoefficients) {
  SdpProblem problem;
  const int x = problem.AddVariable("x", 1.0);
  const int unused = problem.AddVariable("unused", 0.0);
  const int row = problem.AddScalarConstraint();
  problem.AddScalarEntry(row, x, 1.0);
  problem.AddScalarEntry(row, kConstant, -2.0);
  problem.AddScalarEntry(row, unused, 0.0);  // a zero is no coefficient
  SdpSolution solution = SolveSdp(problem);
  ASSERT_EQ(solution.status, SdpStatus::kOptimal) << solution.phase;
  EXPECT_NEAR(solution.x(x), 2.0, kSolutionTol);
  EXPECT_EQ(solution.x(unused), 0.0);
  problem.AddVariable("costly", 1.0);
  EXPECT_EQ(SolveSdp(problem).status, SdpStatus::kUnbounded);
}

TEST(SdpProblem, EvaluatesWhatWasAssembled) {
  SdpProblem problem;
  const int a = problem.AddVariable("a");
  const int b = problem.AddVariable("b");
  const int block = problem.AddLmi(3);
  Mat off(1, 2);
  off << 2.0, 3.0;
  problem.AddLmiBlock(block, a, 0, 1, off);  // rows 0, columns 1..2, mirrored
  problem.AddLmiBlock(block, kConstant, 1, 1, Mat::Identity(2, 2));
  problem.AddLmiEntry(block, b, 0, 0, 1.0);
  problem.AddLmiEntry(block, b, 0, 0, 1.0);  // accumulates
  const int row = problem.AddScalarConstraint();
  problem.AddScalarEntry(row, a, 4.0);
  problem.AddScalarEntry(row, kConstant, -1.0);
  Vec x(2);
  x << 0.5, -1.0;
  Mat expected(3, 3);
  expected << -2.0, 1.0, 1.5, 1.0, 1.0, 0.0, 1.5, 0.0, 1.0;
  EXPECT_TRUE(problem.EvaluateLmi(block, x).isApprox(expected));
  EXPECT_DOUBLE_EQ(problem.EvaluateScalar(row, x), 1.0);
}

TEST(SdpProblem, MisuseThrows) {
  SdpProblem problem;
  EXPECT_THROW(SolveSdp(problem), std::invalid_argument);
  const int x = problem.AddVariable("x", 1.0);
  EXPECT_THROW(SolveSdp(problem), std::invalid_argument);  // no constraints
  EXPECT_THROW(problem.AddLmi(0), std::invalid_argument);
  const int block = problem.AddLmi(2);
  EXPECT_THROW(problem.AddLmiEntry(block, x, 0, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(problem.AddLmiEntry(block + 1, x, 0, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(problem.AddLmiEntry(block, x + 1, 0, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(problem.AddScalarEntry(0, x, 1.0), std::invalid_argument);
  EXPECT_THROW(problem.AddLmiBlock(block, x, 0, 0, Mat::Ones(1, 2)), std::invalid_argument);
  EXPECT_THROW(problem.AddLmiBlock(block, x, 0, 1, Mat::Ones(2, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace bb::sdp
