// The input of a learned policy: the run's feature vector (features.h) followed by the target
// relative to the position those features hold, so one network can follow a goal that moves
// (safe-nav draws a new goal whenever one is reached; Mountain Hike's summit stays):
//
//   [features, target - position],  position = the belief centre's position (belief maps) or the
//                                    observed position (observation map; zeros when the layout
//                                    does not observe it or the observation is missing)
//
// Training and evaluation both write it here, so a policy sees the same vector in both.
#pragma once

#include "bb/core/control.h"
#include "bb/core/linalg.h"
#include "bb/policies/features.h"

namespace bb {

// The input length for a feature vector of feature_dim entries.
inline int LearnedInputDim(int feature_dim) { return feature_dim + 2; }

// out (LearnedInputDim(features.size()) entries) = the input above. Allocation-free.
// std::invalid_argument when the layout's position lies outside the features or the target does
// not have 2 entries.
void WriteLearnedInput(FeatureKind kind, const VecRef& features, const ControlContext& context,
                       Eigen::Ref<Vec> out);

}  // namespace bb
