// The allocation counter moved to the conformance library (bb/conformance/alloc_counter.h, target
// bb::alloc_counter) so that plugin authors get it with the suite; this header keeps the tests'
// spelling bb::testing::AllocationScope.
#pragma once

#include "bb/conformance/alloc_counter.h"

namespace bb::testing {

using conformance::AllocationCount;
using conformance::AllocationScope;

}  // namespace bb::testing
