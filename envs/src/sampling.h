// Sampling helpers shared by the noise generators and the simulator (private to envs).
#pragma once

#include <memory>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/noise_bound.h"
#include "bb/core/random.h"

namespace bb::envs_internal {

// The principal semi-axes of E(0, shape): PsdRangeFactor (core/psd_factor.h), a d x r matrix L
// with E(0, shape) = {L z : |z| <= 1}, largest semi-axis first; r = 0 for a zero shape.
//
// Eigen decompositions are cached per thread (the last few shapes, compared by value), because
// generators are called once per step with the same two bounds; the cache makes the result
// independent of which thread asks and keeps the per-sample cost O(d^2). The returned matrix stays
// valid after it leaves the cache.
std::shared_ptr<const Mat> PrincipalAxes(const MatRef& shape);

// Whitened coordinates of a noise bound: w = Map(z) maps the unit cube [-1, 1]^d (box, d = dim)
// or the unit ball in R^r (ellipsoid, r = rank) onto the bound, gauge(Map(z)) = |z|_inf (box) or
// |z|_2 (ellipsoid).
int WhitenedDim(const NoiseBound& bound);
Vec FromWhitened(const NoiseBound& bound, const VecRef& z);
// The same map into `out` (bound.dim() entries), with the same arithmetic.
void FromWhitenedInto(const NoiseBound& bound, const VecRef& z, Eigen::Ref<Vec> out);

// A vector of r entries the calling thread keeps for that r (allocated by its first use), for
// whitened coordinates; the scratch samplers below fill the same vectors.
Vec& WhitenedScratch(int r);

// UniformOnSphere(rng, r) and UniformInBall(rng, r) (core/random.h), the same draws and values,
// in a vector of r entries the calling thread keeps for that r: allocation-free after the thread's
// first call with each r. Valid until the thread's next call with the same r.
Vec& ScratchUniformOnSphere(Rng& rng, int r);
Vec& ScratchUniformInBall(Rng& rng, int r);

// The "+ corner" of a bound: argmax of sum_i w_i over the set. The vertex +q of a box; for an
// ellipsoid Q 1 / sqrt(1^T Q 1), or the end of the major semi-axis when Q 1 = 0. On the boundary.
Vec AnchorPoint(const NoiseBound& bound);
// The same in a vector the calling thread keeps for the bound's dimension: allocation-free after
// its first call with that dimension. Valid until the thread's next call with it.
const Vec& ScratchAnchorPoint(const NoiseBound& bound);

// Uniform in E(c, P) (uniform in the flat ellipsoid for a singular P), or uniform on its
// boundary (the unit sphere in R^r mapped through the semi-axes).
Vec SampleInEllipsoid(const Ellipsoid& set, Rng& rng);
Vec SampleOnEllipsoidBoundary(const Ellipsoid& set, Rng& rng);

}  // namespace bb::envs_internal
