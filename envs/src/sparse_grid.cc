#include "bb/envs/sparse_grid.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "bb/core/number_text.h"
#include "bb/core/random.h"

namespace bb {
namespace {

std::vector<int> RegularSensors(int n, int p) {
  std::vector<int> sensors(static_cast<std::size_t>(p));
  for (int k = 0; k < p; ++k) {
    sensors[static_cast<std::size_t>(k)] =
        static_cast<int>((2 * static_cast<long long>(k) + 1) * n / (2 * static_cast<long long>(p)));
  }
  return sensors;
}

// A uniform p-subset of 0..n-1: the first p entries of a partial Fisher-Yates shuffle, sorted.
std::vector<int> RandomSensors(int n, int p, std::uint64_t seed) {
  Rng rng = MakeRng(seed, {StableHash("sparse-grid/sensors")});
  std::vector<int> nodes(static_cast<std::size_t>(n));
  std::iota(nodes.begin(), nodes.end(), 0);
  for (int k = 0; k < p; ++k) {
    int pick = k + static_cast<int>(Uniform(rng, 0.0, n - k));
    if (pick >= n) pick = n - 1;  // guards the (impossible in exact arithmetic) edge
    std::swap(nodes[static_cast<std::size_t>(k)], nodes[static_cast<std::size_t>(pick)]);
  }
  nodes.resize(static_cast<std::size_t>(p));
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

SparseMat HeatMatrix(int side, double alpha) {
  const int n = side * side;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(5 * static_cast<std::size_t>(n));
  for (int row = 0; row < side; ++row) {
    for (int col = 0; col < side; ++col) {
      const int i = row * side + col;
      // A = I - alpha L, L = 4 on the diagonal (Dirichlet: missing neighbours are 0) and -1 to
      // each of the up to four neighbours.
      entries.emplace_back(i, i, 1 - 4 * alpha);
      if (row > 0) entries.emplace_back(i, i - side, alpha);
      if (row + 1 < side) entries.emplace_back(i, i + side, alpha);
      if (col > 0) entries.emplace_back(i, i - 1, alpha);
      if (col + 1 < side) entries.emplace_back(i, i + 1, alpha);
    }
  }
  SparseMat a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  return a;
}

}  // namespace

void SparseGrid::InputInto(int t, Eigen::Ref<Vec> u) const {
  u.setConstant(input_amplitude == 0
                    ? 0.0
                    : input_amplitude * std::sin(2 * std::numbers::pi * t / input_period));
}

std::vector<ParamSpec> SparseGridParams(int max_side) {
  const bool dense = max_side <= kDenseGridMaxSide;
  return {
      ParamSpec::Int("side", 4, 2, max_side,
                     dense ? "grid side; n = side^2 states (larger grids, up to side 100: "
                             "beliefbench sparse --side N)"
                           : "grid side; n = side^2 states"),
      // alpha < 1/4 strictly: at 1/4 the checkerboard mode has eigenvalue -1.
      ParamSpec::Double("alpha", 0.2, 1e-6, std::nextafter(0.25, 0.0),
                        "diffusion number of A = I - alpha L (below 1/4 for stability)"),
      ParamSpec::Double("measured", 0.25, 1e-6, 1,
                        "fraction of the nodes with a sensor (p = max(1, round(measured n)))"),
      ParamSpec::Choice("placement", "regular", {"regular", "random"},
                        "sensors evenly spaced in raster order, or a random subset from the seed"),
      ParamSpec::Int("seed", 1, 0, static_cast<long long>(kMaxSeed),
                     "seed of the random sensor placement (not of the noise)"),
      ParamSpec::Double("process_scale", 0.01, 0, 1e6, "process noise box half-width per node"),
      ParamSpec::Double("obs_scale", 0.05, 0, 1e6, "observation noise box half-width per sensor"),
      ParamSpec::Double("initial_radius", 1.0, 0, 1e6,
                        "initial box: 0 +- initial_radius on every node"),
      ParamSpec::Double("input_amplitude", 1.0, 0, 1e6,
                        "amplitude of the heater at the centre node (0: no input)"),
      ParamSpec::Double("input_period", 25, 1e-3, 1e9, "period of the heater input, in steps"),
  };
}

SparseGrid MakeSparseGrid(const ParamValues& params, const std::string& where) {
  SparseGrid grid;
  grid.side = static_cast<int>(params.GetInt("side"));
  grid.alpha = params.GetDouble("alpha");
  const int n = grid.side * grid.side;
  const double measured = params.GetDouble("measured");
  const int p = std::clamp(static_cast<int>(std::lround(measured * n)), 1, n);
  grid.sensors = params.GetString("placement") == "random"
                     ? RandomSensors(n, p, static_cast<std::uint64_t>(params.GetInt("seed")))
                     : RegularSensors(n, p);
  grid.input_amplitude = params.GetDouble("input_amplitude");
  grid.input_period = params.GetDouble("input_period");

  SparseLinearModel& model = grid.model;
  model.A = HeatMatrix(grid.side, grid.alpha);
  model.B.resize(n, 1);
  const int centre = (grid.side / 2) * grid.side + grid.side / 2;
  model.B.insert(centre, 0) = 1;
  model.B.makeCompressed();
  model.C.resize(p, n);
  model.C.reserve(Eigen::VectorXi::Ones(p));
  for (int k = 0; k < p; ++k) model.C.insert(k, grid.sensors[static_cast<std::size_t>(k)]) = 1;
  model.C.makeCompressed();
  model.process_half_widths = Vec::Constant(n, params.GetDouble("process_scale"));
  model.observation_half_widths = Vec::Constant(p, params.GetDouble("obs_scale"));
  const double r0 = params.GetDouble("initial_radius");
  model.initial_box = Box::Centered(Vec::Zero(n), Vec::Constant(n, r0));
  model.Validate(where);
  return grid;
}

SparseGrid MakeSparseGrid(const RawParams& raw, const std::string& where) {
  return MakeSparseGrid(ParamValues::Parse(SparseGridParams(), raw, where), where);
}

}  // namespace bb
