// sparse-grid in the dense catalog: the heat-diffusion grid of sparse_grid.h with dense matrices,
// so that suites can run every dense estimator on it. Small grids only (side <= 32, n <= 1024);
// the high-dimensional track (`beliefbench sparse`) takes it up to side 100 without n x n storage.
#include <fmt/format.h>

#include "bb/core/error.h"
#include "bb/envs/sparse_grid.h"
#include "scenario_impl.h"

namespace bb::envs_internal {
namespace {

std::unique_ptr<Scenario> Make(const ParamValues& params) {
  const auto side = params.GetInt("side");
  if (side > kDenseGridMaxSide) {
    throw InputError(
        "sparse-grid: side",
        fmt::format("{} is above {} for the dense scenario (n x n matrices: {} MB at this "
                    "side); run larger grids on the sparse track: beliefbench sparse --side {}",
                    side, kDenseGridMaxSide, side * side * side * side * 8 / 1000000, side));
  }
  const SparseGrid grid = MakeSparseGrid(params, "sparse-grid");
  // The heater's phase 0 gives amplitude sin(2 pi t / period), the same input as SparseGrid's.
  return std::make_unique<SinusoidInputScenario>(SystemModel(grid.model.ToDense()),
                                                 grid.input_amplitude, grid.input_period,
                                                 std::vector<double>{0.0});
}

}  // namespace

ScenarioDef SparseGridScenario() {
  return {{"sparse-grid",
           "2-D heat diffusion on a side x side grid (A = I - alpha L, zero boundary), sensors "
           "at a fraction of the nodes, box noise, a sinusoidal heater at the centre; dense "
           "form for side <= 32 (the sparse track: beliefbench sparse)",
           SparseGridParams()},
          &Make};
}

}  // namespace bb::envs_internal
