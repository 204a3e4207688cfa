// libFuzzer target: the model file reader (ParseModelFile, bb/envs/model_file.h). An accepted
// model must have the dimensions its keys agree on and only finite numbers, the noise bounds and
// the initial set as the reader promises (non-negative half-widths, symmetric shapes).
#include <cstddef>
#include <cstdint>

#include "bb/core/linalg.h"
#include "bb/envs/model_file.h"
#include "fuzz_check.h"

namespace {

void CheckBound(const bb::NoiseBound& bound, int dim, const char* name) {
  bb::fuzz::Check(bound.dim() == dim, name);
  if (bound.is_box()) {
    bb::fuzz::Check(bb::AllFinite(bound.half_widths()), name);
    bb::fuzz::Check((bound.half_widths().array() >= 0).all(), name);
  } else {
    const bb::Mat& shape = bound.ellipsoid_shape();
    bb::fuzz::Check(shape.rows() == dim && shape.cols() == dim, name);
    bb::fuzz::Check(bb::AllFinite(shape), name);
    bb::fuzz::Check(bb::IsSymmetric(shape), name);
  }
}

void CheckModel(const bb::LinearModel& model) {
  const int n = model.state_dim();
  const int m = model.input_dim();
  const int p = model.obs_dim();
  bb::fuzz::Check(n >= 1 && p >= 1 && m >= 0, "a dimension is 0");
  bb::fuzz::Check(model.A.rows() == n && model.A.cols() == n, "A is not n x n");
  bb::fuzz::Check(model.B.rows() == n && model.B.cols() == m, "B is not n x m");
  bb::fuzz::Check(model.C.rows() == p && model.C.cols() == n, "C is not p x n");
  bb::fuzz::Check(bb::AllFinite(model.A) && bb::AllFinite(model.B) && bb::AllFinite(model.C),
                  "A, B or C is not finite");
  CheckBound(model.process_noise, n, "process_noise");
  CheckBound(model.observation_noise, p, "observation_noise");
  const bb::Ellipsoid& initial = model.initial_set;
  bb::fuzz::Check(initial.dim() == n, "initial_set: not n-dimensional");
  bb::fuzz::Check(initial.shape().rows() == n && initial.shape().cols() == n,
                  "initial_set: shape not n x n");
  bb::fuzz::Check(bb::AllFinite(initial.center()) && bb::AllFinite(initial.shape()),
                  "initial_set: not finite");
  bb::fuzz::Check(bb::IsSymmetric(initial.shape()), "initial_set: shape not symmetric");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = bb::fuzz::Text(data, size);
  bb::fuzz::AcceptsOrRejectsCleanly(
      [&] { CheckModel(bb::ParseModelFile(text, bb::fuzz::kWhere)); });
  return 0;
}
