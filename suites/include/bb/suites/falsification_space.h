// The decision space of falsification: a point of the cube [-1, 1]^d is an initial state inside
// the initial set and noise sequences inside their bounds, i.e. one admissible trajectory of a
// scenario (docs/falsification.md).
#pragma once

#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/trajectory.h"
#include "bb/envs/scenario.h"

namespace bb {

// The radial map of the cube onto the unit ball, z -> z |z|_inf / |z|_2 (0 -> 0): a bijection of
// [-1, 1]^k onto the ball that keeps the gauge (|result|_2 = |z|_inf), so the faces of the cube go
// onto the sphere and a search that reaches a face reaches the boundary of the set.
Vec CubeToBall(const VecRef& z);
// Its inverse on the ball, s -> s |s|_2 / |s|_inf (0 -> 0). Points outside the ball are first
// scaled onto the sphere, so the result is always in the cube.
Vec BallToCube(const VecRef& s);

// Layout of a decision vector z for horizon T (all blocks contiguous, in this order):
//   z_x  (r_0 entries):            x_0 = c_0 + L_0 CubeToBall(z_x), L_0 the principal semi-axes of
//                                   the initial set (r_0 = its rank);
//   z_w,t (d_w entries, t < T - 1): w_t; a box |w_i| <= q_i takes the coordinates directly,
//                                   w = q .* z (d_w = n); an ellipsoid E(0, Q) takes
//                                   w = L_Q CubeToBall(z) (d_w = rank Q);
//   z_v,t (d_v entries, t < T):     v_t, the same for the observation bound.
// Every z in the cube gives x_0 in the initial set and every noise inside its bound (up to the
// round-off of one product by the semi-axes), and every admissible choice is reached (the maps are
// onto), boundaries included.
class FalsificationSpace {
 public:
  // Keeps a reference to the scenario (it must outlive this object). Throws std::invalid_argument
  // for horizon < 1.
  FalsificationSpace(const Scenario& scenario, int horizon);

  int dim() const { return initial_dim_ + (horizon_ - 1) * process_dim_ + horizon_ * obs_dim_; }
  int horizon() const { return horizon_; }
  int initial_dim() const { return initial_dim_; }
  int process_dim() const { return process_dim_; }
  int observation_dim() const { return obs_dim_; }
  const Scenario& scenario() const { return scenario_; }
  // The sizes of the blocks above in order (x_0, w_0..w_{T-2}, v_0..v_{T-1}), empty blocks left
  // out: the groups whose patterns the search's extreme points draw together
  // (CubeSearchOptions::blocks).
  std::vector<int> Blocks() const;

  // The pieces of the decoding (z has dim() entries and lies in the cube; entries outside are
  // clamped). t in [0, T - 2] for the process noise, [0, T - 1] for the observation noise.
  Vec InitialState(const VecRef& z) const;
  Vec ProcessNoise(const VecRef& z, int t) const;
  Vec ObservationNoise(const VecRef& z, int t) const;

  // The trajectory of z: x_0 = InitialState(z), y_t = h(x_t) + v_t, u_t = scenario.Input(t),
  // x_{t+1} = f(x_t, u_t) + w_t (the order of envs' Simulate), every y_t observed, truth included,
  // times 0..T-1. Throws std::invalid_argument when z has the wrong size.
  Trajectory Decode(const VecRef& z) const;

  // A decision vector whose trajectory is `trajectory` (up to round-off): the noise is recovered
  // from the truth (w_t = x_{t+1} - f(x_t, u_t), v_t = y_t - h(x_t)) and mapped back; noise a hair
  // outside its bound is pulled onto it. For seeding a search with the trajectories of noise
  // generators. Throws std::invalid_argument unless the trajectory has T steps, the truth and
  // every observation.
  Vec Encode(const Trajectory& trajectory) const;

 private:
  // Whitened coordinates of one set: a box (w = half_widths .* z) or semi-axes (w = axes s).
  struct Whitening {
    bool box = false;
    Vec half_widths;
    Mat axes;  // d x r, columns sqrt(lambda_i) v_i
    int dim() const { return static_cast<int>(box ? half_widths.size() : axes.cols()); }
  };
  static Whitening Axes(const MatRef& shape);
  static Vec FromCube(const Whitening& w, const VecRef& z);
  static Vec ToCube(const Whitening& w, const VecRef& value);

  const Scenario& scenario_;
  int horizon_;
  Whitening initial_;
  Whitening process_;
  Whitening obs_;
  int initial_dim_;
  int process_dim_;
  int obs_dim_;
};

}  // namespace bb
