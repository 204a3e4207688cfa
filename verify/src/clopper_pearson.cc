#include "bb/verify/clopper_pearson.h"

#include <fmt/format.h>

#include <boost/math/distributions/beta.hpp>
#include <stdexcept>

namespace bb {

ProportionInterval ClopperPearson(std::int64_t successes, std::int64_t trials, double confidence) {
  if (trials < 0 || successes < 0 || successes > trials) {
    throw std::invalid_argument(fmt::format(
        "ClopperPearson: need 0 <= successes <= trials, got {} of {}", successes, trials));
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument(
        fmt::format("ClopperPearson: confidence must be in (0, 1), got {}", confidence));
  }
  ProportionInterval out;
  if (trials == 0) return out;
  const double alpha = 1.0 - confidence;
  const auto x = static_cast<double>(successes);
  const auto n = static_cast<double>(trials);
  if (successes > 0) {
    out.low =
        boost::math::quantile(boost::math::beta_distribution<double>(x, n - x + 1), alpha / 2);
  }
  if (successes < trials) {
    out.high =
        boost::math::quantile(boost::math::beta_distribution<double>(x + 1, n - x), 1 - alpha / 2);
  }
  return out;
}

}  // namespace bb
