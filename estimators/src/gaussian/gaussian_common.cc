#include "gaussian_common.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <stdexcept>

namespace bb::gaussian_internal {

ParamSpec ConfidenceParam() {
  return ParamSpec::Double("confidence", 0.99, 0.5, 0.999999,
                           "belief set = chi-square ellipsoid at this level");
}

ParamSpec UpdateFormParam() {
  return ParamSpec::Choice("update", "joseph", {"joseph", "standard"},
                           "covariance update: Joseph form (stays PSD) or (I - K H) Sigma");
}

UpdateForm UpdateFormFromParams(const ParamValues& params) {
  return params.GetString("update") == "joseph" ? UpdateForm::kJoseph : UpdateForm::kStandard;
}

namespace {

double CheckedConfidence(double confidence) {
  if (!(confidence > 0 && confidence < 1)) {
    throw std::invalid_argument("Gaussian filter: confidence must be in (0, 1)");
  }
  return confidence;
}

}  // namespace

double ChiSquareQuantile(int state_dim, double confidence) {
  return boost::math::quantile(boost::math::chi_squared(state_dim), CheckedConfidence(confidence));
}

}  // namespace bb::gaussian_internal
