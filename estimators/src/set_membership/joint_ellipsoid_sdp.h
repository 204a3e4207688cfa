// The optimal joint prediction-and-update ellipsoid of derivations.md §4 (the SBRL paper's
// Theorem 3.1, corrected) as an SDP, solved by sdp::SolveSdp and verified afterwards.
//
// One step: the state before the step is x = c + E z (|z| <= 1, E E^T = P), the prediction is
// x+ = c_hat + F z + G_w r with c_hat = A c + B u, F = A E, and the measurement y = C x+ + G_v s.
// The process noise w = G_w r is a box (G_w = diag(q), |r_i| <= 1: each r_i its own segment) or
// an ellipsoid (G_w = Q^1/2, |r| <= 1); the observation noise v = G_v s likewise (a box: one
// constraint per row). The update-only step of the first measurement (no prediction before it)
// is the same with F = E, c_hat = c and no r. With xi = [1; z; r; s]:
//   x+ - c+ = Phi xi,  Phi = [c_hat - c+, F, G_w, 0],
//   Gamma xi = 0,      Gamma = [C c_hat - y, C F, C G_w, G_v]   (the measurement).
// By the S-procedure (one multiplier tau_g >= 0 per constraint |xi_g|^2 <= 1) and a Schur
// complement, x+ is in E(c+, P+) for every feasible xi when
//   [[P+, Phi N], [N^T Phi^T, N^T Pi N]] >= 0,   Pi = diag(1 - sum_g tau_g, tau_g I_g ...),
// with N an orthonormal basis of null(Gamma) (El Ghaoui and Calafiore 2001; Calafiore 2005).
// Null-space form: minimise tr P+ over (P+, c+, tau) subject to that LMI and tau >= 0.
// Gain form (the paper's, corrected): c+ = c_hat + K (y - C c_hat) with an unknown gain K, no
// Gamma: Phi = [0, (I - K C) F, (I - K C) G_w, -K G_v], LMI [[P+, Phi], [Phi^T, Pi]] >= 0; valid
// for every K and never tighter than the null-space form (on null(Gamma) the two Phi agree, so a
// gain-form certificate restricted to range(N) is a null-space one).
//
// The problem is solved in units of s = sqrt(|F|_F^2 + |G_w|_F^2) (the size of the predicted
// set), so SDPA sees O(1) numbers whatever the scale of the model. It is always strictly feasible
// (equal multipliers summing to less than 1 make Pi positive definite, and a large P+ does the
// rest), so an "infeasible" verdict is a numerical failure, never a statement about the data.
#pragma once

#include <string>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "sdp_problem.h"

namespace bb {

enum class JointSdpForm { kNullSpace, kGain };

// The data of one step (see the file comment). F may have any number of columns (zero columns
// are dropped); G_w has 0 columns for the update-only step.
struct JointStepData {
  Vec predicted_center;  // c_hat
  Mat state_factor;      // F (n x nz)
  Mat process_factor;    // G_w (n x nw)
  bool process_box = true;
  Mat obs_matrix;  // C (p x n)
  Vec y;
  Mat obs_factor;  // G_v (p x nv)
  bool obs_box = true;
};

struct JointSdpOptions {
  JointSdpForm form = JointSdpForm::kNullSpace;
  sdp::SdpOptions solver;
  // Largest trace that the verification may add to the solver's P+ before the answer is
  // rejected, in units of s^2 = |F|_F^2 + |G_w|_F^2 (the trace scale of the prediction, the unit
  // of the scaled problem; see JointStepResult::inflation). Relative to the prediction rather
  // than to P+ because the solver's accuracy is absolute in the scaled problem: for a nearly
  // point-like intersection (tangent sets) an accurate answer still needs an addition that is
  // large relative to its own tiny trace. 1e-6 is ten times SDPA's default tolerance.
  double max_inflation = 1e-6;
};

struct JointStepResult {
  sdp::SdpStatus solver = sdp::SdpStatus::kFailed;
  // True when `set` is a verified outer bound: the solver converged and the LMI, re-assembled
  // from its P+, c+ and multipliers in double precision, holds after an inflation of at most
  // max_inflation. Only then is `set` meaningful.
  bool verified = false;
  Ellipsoid set;
  double solver_trace = 0;  // tr P+ as returned by the solver (model units)
  // (tr(set) - solver_trace) / s^2: what the verification added (see VerifiedShape in the .cc).
  double inflation = 0;
  int iterations = 0;
  std::string phase;  // SDPA's phase string
};

// Builds, solves and verifies the SDP of one step. Allocates (SDPA and the Eigen work).
JointStepResult SolveJointStep(const JointStepData& data, const JointSdpOptions& options);

}  // namespace bb
