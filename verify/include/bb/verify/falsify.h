// A budgeted black-box maximiser over the cube [-1, 1]^d: the search engine of falsification
// (docs/falsification.md). It knows nothing about estimators or scenarios; suites/falsification.h
// maps a point of the cube to noise sequences and an initial state and evaluates the estimator.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bb/core/linalg.h"

namespace bb {

// The objective: any value, NaN and +-infinity included. z always lies in [-1, 1]^d.
using CubeObjective = std::function<double(const VecRef& z)>;

struct CubeSearchOptions {
  // Objective evaluations in total, the starts included: the search never calls the objective
  // more often. At least 1.
  int budget = 20000;
  // Seeds every random choice (NLopt's generator included): the same seed, options and
  // (deterministic) objective give the same evaluations in the same order.
  std::uint64_t seed = 0;
  // Points evaluated first, in order (clamped into the cube; each must have d entries), e.g. the
  // decision vectors of known worst-case inputs: the result is never worse than the best of them.
  std::vector<Vec> starts = {};
  // Share of the budget left after the starts spent on random extreme points of the cube: worst
  // cases of bounded inputs often sit there (bang-bang noise, a state at the end of a semi-axis),
  // and uniform sampling in high dimension never comes close. Half of them are vertices of the
  // whole cube (every coordinate +-1, independent fair signs); in the other half each block (see
  // `blocks`) independently takes one of four patterns with equal probability: a vertex of the
  // block, the end of one semi-axis (one coordinate +-1, the others 0), the centre of a face or
  // edge (a random subset of coordinates at +-1, the others 0), or a point of such a face (the
  // others uniform in [-1, 1]). In [0, 1].
  double vertex_fraction = 0.05;
  // Sizes of consecutive groups of coordinates that belong together (e.g. the coordinates of one
  // noise vector), in order; they must sum to the dimension. Empty: the whole cube is one block.
  std::vector<int> blocks = {};
  // Share of the budget left after the starts and vertices that goes to the global phase; the rest
  // polishes locally. In [0, 1].
  double global_fraction = 0.5;
  // Stop as soon as a value above this is found (+infinity: spend the whole budget).
  double stop_above = std::numeric_limits<double>::infinity();
};

// Returns a description of the first problem, or an empty string when the options are valid.
std::string ValidateCubeSearchOptions(const CubeSearchOptions& options, int dim);

struct CubeSearchResult {
  // The largest value seen (+infinity if one was; NaN values never count). -infinity when every
  // evaluation gave NaN.
  double value = -std::numeric_limits<double>::infinity();
  Vec point;                 // where it was seen (the first such point); empty if value = -infinity
  int evaluations = 0;       // objective calls made, <= budget
  int best_evaluation = -1;  // 0-based index of the call that gave `value`
  int nan_evaluations = 0;   // calls that returned NaN
  double start_value = -std::numeric_limits<double>::infinity();  // best over options.starts
  bool stopped_early = false;  // stop_above was exceeded, or +infinity was found
};

// Maximises f over [-1, 1]^dim (dim >= 1):
//  1. the starts, in order;
//  2. vertex_fraction of the remaining budget on random extreme points of the cube (vertices, and
//     per block semi-axis ends, face and edge centres and face points; see vertex_fraction);
//  3. global: NLopt's GN_CRS2_LM (controlled random search with local mutation, Kaelo and Ali
//     2006) on the cube, from the best point so far, with global_fraction of the remaining budget;
//  4. local: NLopt's LN_SBPLX (Rowan's subplex) from the best point so far with the rest, restarted
//     from the best point with a smaller initial step whenever it converges early, and with a new
//     global round (3) when the step has shrunk to nothing.
// Every evaluation is tracked, so the result is the best point of all phases. NaN is "no
// information": NLopt sees -HUGE_VAL there and the point is never the result. +infinity is the
// largest possible value and ends the search (nothing can beat it). An exception thrown by f stops
// the search and is rethrown. Throws std::invalid_argument for invalid options.
// No guarantee of finding the global maximum: it is a heuristic search, and a value it did not
// find may still exist.
CubeSearchResult MaximizeOnCube(int dim, const CubeObjective& f,
                                const CubeSearchOptions& options = {});

}  // namespace bb
