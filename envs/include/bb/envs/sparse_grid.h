// sparse-grid: heat diffusion on a side x side grid (n = side^2 up to 10 000), the model of the
// high-dimensional track. Built as a SparseLinearModel (O(n) memory) for the sparse estimators
// (sparse/), and offered as a dense Scenario in the catalog for side <= kDenseGridMaxSide.
//
// Dynamics: x+ = A x + B u + w with A = I - alpha L, L the 5-point Laplacian with a zero
// (Dirichlet) boundary: the nodes beyond the edge are held at 0, so every diagonal entry of L is
// 4. L's eigenvalues lie in (0, 8), so A's lie in (1 - 8 alpha, 1): stable for alpha < 1/4. One
// heater input at the centre node, u = amplitude sin(2 pi t / period) (B has one entry 1).
// Sensors: C selects `measured` of the nodes (p = max(1, round(measured n))), either evenly spaced
// in raster order (`regular`: node floor((2k + 1) n / (2 p)) for k = 0..p-1) or a uniform random
// subset drawn from the seed (`random`), sorted. Noise: boxes |w_i| <= process_scale,
// |v_j| <= obs_scale; x_0 in the box 0 +- initial_radius.
#pragma once

#include <string>
#include <vector>

#include "bb/core/params.h"
#include "bb/core/sparse_linear_model.h"

namespace bb {

// The dense catalog form refuses larger grids (n x n doubles: 8 MB at side 32, 800 MB at 100).
inline constexpr int kDenseGridMaxSide = 32;
inline constexpr int kSparseGridMaxSide = 100;

struct SparseGrid {
  int side = 0;
  double alpha = 0;
  SparseLinearModel model;
  std::vector<int> sensors;  // the measured nodes, increasing (row-major node index)
  double input_amplitude = 0;
  double input_period = 1;

  // u_t (one entry): amplitude sin(2 pi t / period).
  void InputInto(int t, Eigen::Ref<Vec> u) const;
};

// The parameters of sparse-grid, `side` up to max_side: kSparseGridMaxSide on the sparse track,
// kDenseGridMaxSide in the dense catalog. `alpha` is declared up to the largest double below 1/4.
std::vector<ParamSpec> SparseGridParams(int max_side = kSparseGridMaxSide);
// Throws InputError(where, ...) for a bad parameter.
SparseGrid MakeSparseGrid(const ParamValues& params, const std::string& where);
SparseGrid MakeSparseGrid(const RawParams& raw, const std::string& where = "sparse-grid");

}  // namespace bb
