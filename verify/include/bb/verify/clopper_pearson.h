// The Clopper-Pearson ("exact") confidence interval of a binomial proportion.
#pragma once

#include <cstdint>

namespace bb {

struct ProportionInterval {
  double low = 0.0;
  double high = 1.0;
};

// The two-sided Clopper-Pearson interval at `confidence` (0.95 gives a 95 % interval) for
// `successes` out of `trials`: low = Beta quantile at alpha/2 with (x, n - x + 1), high = Beta
// quantile at 1 - alpha/2 with (x + 1, n - x), alpha = 1 - confidence (Clopper and Pearson 1934).
// low = 0 when x = 0 and high = 1 when x = n, where the Beta distribution is undefined; with no
// trials the interval is the uninformative [0, 1]. The interval's coverage is at least
// `confidence` for every true proportion (it is conservative).
// Throws std::invalid_argument unless 0 <= successes <= trials and 0 < confidence < 1.
ProportionInterval ClopperPearson(std::int64_t successes, std::int64_t trials,
                                  double confidence = 0.95);

}  // namespace bb
