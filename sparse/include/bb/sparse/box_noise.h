// Noise inside a box for the sparse track, O(n) a sample. envs' NoiseGenerator works on a
// NoiseBound, whose box form also stores the n x n diag(q^2) (800 MB at n = 10 000), so the track
// draws its own: the same three box generators with the same draws (a test checks them against
// envs' on a small box), so a sparse run and a dense one see the same noise.
#pragma once

#include <string>

#include "bb/core/linalg.h"
#include "bb/core/random.h"

namespace bb {

enum class BoxNoiseKind {
  kUniform,   // independent uniform components
  kBoundary,  // uniform, then one axis (among the nonzero ones, uniformly) at a random +-q_i
  kVertex,    // every component at a random +-q_i (a corner)
};

// "uniform", "boundary", "vertex"; InputError(where, ...) listing them otherwise.
BoxNoiseKind ParseBoxNoise(const std::string& name, const std::string& where);
std::string ToString(BoxNoiseKind kind);

// A sample of the kind within |w_i| <= half_widths_i into `out` (the same size), from rng.
void SampleBoxNoise(BoxNoiseKind kind, const VecRef& half_widths, Rng& rng, Eigen::Ref<Vec> out);

// x_0 for a trial: uniform in the box centre +- half_widths for kUniform; on its boundary (the
// same draw as the noise, shifted) for the worst-case kinds, as envs puts x_0 on the boundary of
// the initial set for them.
void SampleInitialInBox(BoxNoiseKind kind, const VecRef& centre, const VecRef& half_widths,
                        Rng& rng, Eigen::Ref<Vec> out);

}  // namespace bb
