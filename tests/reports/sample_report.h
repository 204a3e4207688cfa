// A hand-made Report for the writer tests: three cells, one with awkward values, one failed.
#pragma once

#include "bb/reports/report.h"

namespace bb::testing {

Report SampleReport();

}  // namespace bb::testing
