// Round-off tolerances shared by the strip and ellipsoidal intersectors (intersection.h): the
// slack on the measurement set, the flat-direction band of the emptiness test, the Gershgorin
// cover added to the updated shape and the rank-one and thinness tests. Internal to bb_core.
#pragma once

namespace bb::intersection_internal {

// Relative slack on the measurement set (strip half-width, ellipsoidal radius): covers the
// round-off of the innovation d = y - C c, which is at most ~(n + 1) eps / 2 (|y| + |C| |c|)
// (7e-15 for n = 64); 1e-13 leaves a factor ~14. Without it, data exactly tangent to E (boundary
// noise on a boundary state) could be declared inconsistent by round-off.
inline constexpr double kRelSlack = 1e-13;

// Round-off of S = a^T P a (and of v^T S v): |fl(S) - S| <= n eps |a|^T |P| |a| <= n eps |a|^2 tr P
// (Cauchy-Schwarz on a PSD P). 1e-13 ~ 450 eps covers n <= 64 with margin. It matters only when P
// is (nearly) flat along a, where sqrt(S) is then uncertain by up to sqrt(1e-13 |a|^2 tr P). It
// widens the emptiness test only; data inside that band (nearly tangent) get a strip (or radius)
// enlarged just enough to be consistent, which is a superset and so still sound.
inline constexpr double kFlatRoundoff = 1e-13;

// Relative size of the Gershgorin bound on the round-off of the shape update that is added to
// P+: each entry of P - beta g g^T (or P - H Phi H^T) is computed with an error below ~4 eps
// (|P_ij| + |correction_ij|) (two products, a difference, the scaling), plus the error that g or
// H brings in; 1e-14 ~ 45 eps. It adds at most ~2e-14 n of tr P+, and it keeps directions in
// which P+ is thin relative to |P| (cond(P+) above ~1e6) from rounding below the exact bound.
inline constexpr double kShapeRoundoff = 1e-14;

// P is treated as rank one along g = P a when tr P - |g|^2 / S <= kRankOneTol tr P. For an exactly
// rank-one P the computed value is below ~3 n eps (4e-14 for n = 64). E is then the segment
// c + tau g / sqrt(S), |tau| <= 1, and the result is its exact sub-segment (exact in 1-D).
inline constexpr double kRankOneTol = 1e-13;

// E is negligibly thin along a when sqrt(S) < kThinRatio * (r + slack): the strip can then only
// shave a sliver (relative 1e-8) off E, and keeping E avoids polynomial coefficients near overflow.
inline constexpr double kThinRatio = 1e-8;

}  // namespace bb::intersection_internal
