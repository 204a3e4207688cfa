// sparse-grid in the dense catalog: the heat-diffusion grid of sparse_grid.h with dense matrices,
// so that suites can run every dense estimator on it. Small grids only: `side` is declared up to
// 32 (n <= 1024, 8 MB a matrix), and its help points to the high-dimensional track
// (`beliefbench sparse`), which takes it up to side 100 without n x n storage.
#include "bb/envs/sparse_grid.h"
#include "scenario_impl.h"

namespace bb::envs_internal {
namespace {

std::unique_ptr<Scenario> Make(const ParamValues& params) {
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
           SparseGridParams(kDenseGridMaxSide)},
          &Make};
}

}  // namespace bb::envs_internal
