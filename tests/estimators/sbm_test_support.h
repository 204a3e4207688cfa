// Support for the sbm tests (sbm_test.cc, sbm_fixed_size_test.cc).
#pragma once

#include <cstdio>
#include <string>

#include "bb/core/linalg.h"

namespace bb::testing {

// "a,b;c,d" for the gain_matrix parameter, written exactly.
inline std::string GainText(const Mat& k) {
  std::string text;
  for (Eigen::Index i = 0; i < k.rows(); ++i) {
    if (i > 0) text += ";";
    for (Eigen::Index j = 0; j < k.cols(); ++j) {
      if (j > 0) text += ",";
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.17g", k(i, j));
      text += buffer;
    }
  }
  return text;
}

}  // namespace bb::testing
